// Simulated people: they arrive at the site's entrances as a Poisson process whose rate follows
// the site's busyness by local weekday and hour, walk the aisle graph to a few places they like
// (stopping at each for a while), and leave. Their trajectories are the ground truth.
#pragma once

#include <string>
#include <vector>

#include "sim/site_layout.h"

namespace cleanmap::sim {

struct CrowdConfig {
  double sample_s = 0.5;                    // trajectory sample period
  double min_speed = 0.8, max_speed = 1.3;  // m/s walking
  int min_stops = 3, max_stops = 8;
  double min_dwell_s = 10, max_dwell_s = 120;  // standing at a stop
  double lane_offset_m = 0.4;  // people walk off the aisle centre line by up to this
  // People standing at one stop keep at least this far apart (centre to centre): strangers at a
  // shelf stand a step apart, and bodies cannot overlap. A later arrival steps back along the way
  // they came, or to the aisle's other side, to the first spot that is free for their whole stay.
  double personal_space_m = 0.75;
  // Walking, people keep at least passing_gap_m between their bodies and those of everyone
  // simulated before them (0: they walk through one another, as the simulator once had them):
  // they step aside up to max_sidestep_m off their way, never into the structure, looking 2 s
  // ahead. At a stop they stand where nobody before them passes during their stay, if they can.
  double passing_gap_m = 0.25;
  double max_sidestep_m = 1.0;
};

struct TruthPoint {
  double t, x, y;
};

enum class Carrying { kNothing, kTrolley, kLuggage };
const char* ToString(Carrying c);

// What a person wears, as lidar reflectivity (0-100) per body part (world.h).
struct Clothes {
  float legs = 25.0f, torso = 25.0f, arms = 25.0f, head = 25.0f;
};

struct PersonTrack {
  int id = 0;
  Clothes clothes;
  double radius = 0.21, height = 1.75;  // radius: half the shoulder width
  Carrying carrying = Carrying::kNothing;
  std::vector<TruthPoint> points;  // by time
};

// Everyone who is on site at some time in [t0, t1) (UTC seconds), with `timezone` the site's
// IANA zone. Deterministic for a seed.
std::vector<PersonTrack> SimulateCrowd(const SiteLayout& layout, double t0, double t1,
                                       const std::string& timezone, const CrowdConfig& config,
                                       unsigned seed);

// The site's boxes and the people at time t, as bodies (world.h): legs apart and swinging while
// they walk, arms swinging against them, a trolley pushed ahead (hands on it) or a suitcase
// pulled behind (as boxes, wall = false). About one in twelve is a child.
World WorldAt(const SiteLayout& layout, const std::vector<PersonTrack>& people, double t);

}  // namespace cleanmap::sim
