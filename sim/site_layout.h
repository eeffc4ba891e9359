// Generated sites for the simulator: the fixed structure (walls, shelves, counters, racks) as
// boxes, a graph of walkable aisles people move along, where they like to go, when the site is
// busy, and the route a cleaning robot drives.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "maps/mission_data.h"
#include "maps/weekly_hours.h"
#include "sim/world.h"

namespace cleanmap::sim {

struct SiteLayout {
  std::string kind;             // supermarket | airport | warehouse
  double width = 0, depth = 0;  // the hall: x in [0, width], y in [0, depth]
  std::vector<WorldBox> boxes;
  std::vector<Eigen::Vector2d> nodes;           // aisle graph, map frame
  std::vector<std::vector<int>> edges;          // adjacency
  std::vector<double> attraction;               // per node: how likely people go there
  std::vector<int> entrances;                   // nodes where people enter and leave
  std::vector<Eigen::Vector2d> robot_route;     // a closed cleaning loop along the aisles
  double arrivals_per_hour = 60;                // at busyness 1
  double trolley_share = 0, luggage_share = 0;  // of people pushing a trolley / pulling luggage
  maps::WeeklyHours opening_hours;              // on the site's clocks; nobody arrives outside them
  // Busyness (multiplier of arrivals) by local weekday (0 = Monday) and hour; 0 = closed.
  double Busyness(int weekday, double hour) const;
};

// Throws InvalidInput for an unknown kind.
SiteLayout MakeSiteLayout(const std::string& kind);

// The cleaning zones a site of this layout would be given: its aisles, and the supermarket's
// entrance and checkout, the airport's check-in hall, the warehouse's loading bay.
std::vector<maps::Zone> SiteZones(const SiteLayout& layout);

// The node path from a to b along the aisle graph (shortest, Dijkstra on lengths).
std::vector<int> ShortestPath(const SiteLayout& layout, int a, int b);

}  // namespace cleanmap::sim
