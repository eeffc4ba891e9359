#include "sim/site_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "common/errors.h"

namespace cleanmap::sim {
namespace {

struct Row {  // a row of boxes along x
  double y, depth, height;
  std::vector<std::pair<double, double>> spans;  // x ranges
  float intensity;
};

void AddWalls(SiteLayout* s, double height) {
  const double t = 0.2;
  auto wall = [&](double x0, double y0, double x1, double y1) {
    s->boxes.push_back({{x0, y0, 0}, {x1, y1, height}, 90.0f, true});
  };
  wall(-t, -t, s->width + t, 0);
  wall(-t, s->depth, s->width + t, s->depth + t);
  wall(-t, 0, 0, s->depth);
  wall(s->width, 0, s->width + t, s->depth);
}

void AddRows(SiteLayout* s, const std::vector<Row>& rows) {
  for (const Row& r : rows) {
    for (const auto& [x0, x1] : r.spans) {
      s->boxes.push_back(
          {{x0, r.y - r.depth / 2, 0}, {x1, r.y + r.depth / 2, r.height}, r.intensity, true});
    }
  }
}

// Nodes on a grid of aisle lines (y) and columns (x); edges along each aisle and along the
// `connector` columns between neighbouring aisles.
void AddGrid(SiteLayout* s, const std::vector<double>& aisles, const std::vector<double>& columns,
             const std::vector<double>& connectors, const std::vector<double>& aisle_weight) {
  const size_t nx = columns.size();
  for (size_t a = 0; a < aisles.size(); ++a) {
    for (size_t c = 0; c < nx; ++c) {
      s->nodes.emplace_back(columns[c], aisles[a]);
      s->attraction.push_back(aisle_weight[a]);
    }
  }
  s->edges.assign(s->nodes.size(), {});
  auto link = [&](size_t i, size_t j) {
    s->edges[i].push_back(static_cast<int>(j));
    s->edges[j].push_back(static_cast<int>(i));
  };
  for (size_t a = 0; a < aisles.size(); ++a) {
    for (size_t c = 0; c + 1 < nx; ++c) link(a * nx + c, a * nx + c + 1);
    if (a + 1 == aisles.size()) continue;
    for (size_t c = 0; c < nx; ++c) {
      if (std::find(connectors.begin(), connectors.end(), columns[c]) != connectors.end()) {
        link(a * nx + c, (a + 1) * nx + c);
      }
    }
  }
  // The robot: along every aisle, alternating direction, then back to the start.
  for (size_t a = 0; a < aisles.size(); ++a) {
    const bool forward = a % 2 == 0;
    s->robot_route.emplace_back(forward ? columns.front() : columns.back(), aisles[a]);
    s->robot_route.emplace_back(forward ? columns.back() : columns.front(), aisles[a]);
  }
}

}  // namespace

double SiteLayout::Busyness(int weekday, double hour) const {
  if (!opening_hours.Contains((weekday * 24.0 + hour) * 3600.0)) return 0.0;
  if (kind == "supermarket") {
    double b = 1.0;
    if (hour < 10) b = 0.4;                // quiet mornings
    if (hour >= 12 && hour < 14) b = 2.2;  // lunch
    if (hour >= 17 && hour < 19) b = 1.8;  // after work
    if (weekday == 5) b *= 1.5;            // Saturday
    return b;
  }
  if (kind == "airport") {
    if ((hour >= 6 && hour < 8) || (hour >= 16 && hour < 18)) return 2.0;  // departure waves
    return weekday >= 4 ? 1.3 : 1.0;                                       // Fri-Sun busier
  }
  return hour >= 12 && hour < 13 ? 0.3 : 1.0;  // lunch break
}

SiteLayout MakeSiteLayout(const std::string& kind) {
  SiteLayout s;
  s.kind = kind;
  if (kind == "supermarket") {
    s.width = 40, s.depth = 24;
    s.opening_hours = maps::ParseWeeklyHours({"mon-sat 08:00-21:00", "sun 09:00-13:00"});
    AddWalls(&s, 3.0);
    std::vector<Row> rows;
    for (double y : {4.5, 8.5, 12.5, 16.5, 20.5}) {
      rows.push_back({y, 1.0, 1.8, {{6, 18}, {22, 34}}, 70.0f});
    }
    AddRows(&s, rows);
    // Aisles between the rows; produce by the entrance is busiest, the back aisle quiet.
    AddGrid(&s, {2.5, 6.5, 10.5, 14.5, 18.5, 22.5}, {3, 12, 20, 28, 37}, {3, 20, 37},
            {3.0, 1.0, 2.0, 1.2, 0.8, 0.4});
    s.entrances = {0};
    s.arrivals_per_hour = 150;
    s.trolley_share = 0.35;
  } else if (kind == "airport") {
    s.width = 60, s.depth = 30;
    s.opening_hours = maps::ParseWeeklyHours({"mon-sun 05:00-23:00"});
    AddWalls(&s, 6.0);
    AddRows(&s, {{22, 1.2, 1.1, {{8, 16}, {20, 28}, {32, 40}, {44, 52}}, 110.0f},  // check-in
                 {10, 0.6, 0.5, {{10, 18}, {26, 34}, {42, 50}}, 50.0f}});          // benches
    AddGrid(&s, {5, 15, 19, 26}, {4, 18, 30, 42, 56}, {4, 18, 30, 42, 56}, {1.0, 0.8, 2.5, 1.5});
    s.entrances = {0, 4};
    s.arrivals_per_hour = 240;
    s.luggage_share = 0.6;
    s.trolley_share = 0.1;  // baggage trolleys
  } else if (kind == "warehouse") {
    s.width = 50, s.depth = 30;
    s.opening_hours = maps::ParseWeeklyHours({"mon-fri 07:00-16:00"});  // shifts on weekdays
    AddWalls(&s, 8.0);
    std::vector<Row> rows;
    for (double y : {5.0, 10.0, 15.0, 20.0, 25.0}) {
      rows.push_back({y, 1.2, 2.5, {{5, 23}, {27, 45}}, 60.0f});
    }
    AddRows(&s, rows);
    AddGrid(&s, {2.5, 7.5, 12.5, 17.5, 22.5, 27.5}, {2.5, 14, 25, 36, 47.5}, {2.5, 25, 47.5},
            {1.5, 1.0, 1.0, 1.0, 1.0, 0.6});
    s.entrances = {0};
    s.arrivals_per_hour = 30;
    s.trolley_share = 0.25;  // pallet trucks and carts
  } else {
    throw InvalidInput("unknown site kind '" + kind + "': supermarket, airport or warehouse");
  }
  return s;
}

namespace {

maps::Zone Rectangle(const std::string& name, double x0, double y0, double x1, double y1) {
  return {name, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

}  // namespace

std::vector<maps::Zone> SiteZones(const SiteLayout& s) {
  std::vector<maps::Zone> zones;
  if (s.kind == "supermarket") {
    // The front aisle (y < 4) holds the entrance on the left and the tills on the right; the
    // aisles run between the five shelf rows (y 4.5, 8.5 ... 20.5, each 1 m deep).
    zones.push_back(Rectangle("entrance", 0.5, 0.5, 12, 4));
    zones.push_back(Rectangle("checkout", 26, 0.5, 39.5, 4));
    for (int k = 0; k < 4; ++k) {
      const double y0 = 5 + 4.0 * k;
      zones.push_back(Rectangle("aisle-" + std::to_string(k + 1), 5, y0, 35, y0 + 3));
    }
    zones.push_back(Rectangle("back-aisle", 3, 21, 37, 23.5));
  } else if (s.kind == "airport") {
    zones.push_back(Rectangle("check-in", 6, 17, 54, 21.4));
    zones.push_back(Rectangle("concourse", 4, 12, 56, 17));
    zones.push_back(Rectangle("gates", 4, 1, 56, 9.5));
  } else if (s.kind == "warehouse") {
    zones.push_back(Rectangle("loading-bay", 0.5, 0.5, 49.5, 4.2));
    for (int k = 0; k < 4; ++k) {
      const double y0 = 5.8 + 5.0 * k;
      zones.push_back(Rectangle("aisle-" + std::to_string(k + 1), 4, y0, 46, y0 + 3.4));
    }
  }
  return zones;
}

std::vector<int> ShortestPath(const SiteLayout& s, int a, int b) {
  const size_t n = s.nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> previous(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[static_cast<size_t>(a)] = 0;
  queue.emplace(0.0, a);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[static_cast<size_t>(u)]) continue;
    if (u == b) break;
    for (int v : s.edges[static_cast<size_t>(u)]) {
      const double nd =
          d + (s.nodes[static_cast<size_t>(u)] - s.nodes[static_cast<size_t>(v)]).norm();
      if (nd < dist[static_cast<size_t>(v)]) {
        dist[static_cast<size_t>(v)] = nd;
        previous[static_cast<size_t>(v)] = u;
        queue.emplace(nd, v);
      }
    }
  }
  std::vector<int> path;
  for (int v = b; v != -1; v = previous[static_cast<size_t>(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  if (path.front() != a) return {};
  return path;
}

}  // namespace cleanmap::sim
