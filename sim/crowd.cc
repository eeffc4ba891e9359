#include "sim/crowd.h"

#include <date/tz.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <random>

#include "common/errors.h"
#include "sim/crowd_space.h"

namespace cleanmap::sim {
namespace {

struct LocalTime {
  int weekday;  // 0 = Monday
  double hour;
};

LocalTime Local(const date::time_zone* zone, double t) {
  using namespace std::chrono;
  const auto sys = sys_seconds(seconds(static_cast<int64_t>(std::floor(t))));
  const auto local = zone->to_local(sys);
  const auto day = date::floor<date::days>(local);
  const date::weekday wd{day};
  const double hour = duration<double>(local - day).count() / 3600.0;
  return {static_cast<int>((wd.c_encoding() + 6) % 7), hour};
}

// Near-infrared reflectivity: black cloth a few percent, white cotton 60-80, skin 30-50, hair
// and faces seen from behind or in front somewhere between.
Clothes RandomClothes(std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Clothes c;
  c.torso = 5.0f + 75.0f * unit(rng);
  c.legs = 5.0f + 45.0f * unit(rng);
  c.arms = unit(rng) < 0.5f ? 30.0f + 20.0f * unit(rng) : c.torso;  // short sleeves: skin
  c.head = 10.0f + 30.0f * unit(rng);
  return c;
}

// An adult's build from the crowd's own stream (as it always was); about one in twelve people a
// child instead, and everyone's clothes, from the build stream.
void DrawBody(std::mt19937& rng, std::mt19937& build_rng, PersonTrack& p) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  p.radius = 0.17 + 0.08 * unit(rng);  // half the shoulder width
  p.height = 1.55 + 0.35 * unit(rng);
  if (unit(build_rng) < 0.08) {
    p.height = 1.0 + 0.45 * unit(build_rng);
    p.radius = 0.12 + 0.05 * unit(build_rng);
  }
  p.clothes = RandomClothes(build_rng);
}

// Where people stand at each stop, and when, so that later arrivals keep their distance.
class StopSpots {
 public:
  explicit StopSpots(double spacing) : spacing_(spacing) {}

  // The first of `candidates` nobody else stands near during [from, to] and where `room` (the
  // gap left by everyone simulated before, over that time) is not negative; failing that, the one
  // that comes closest to both. The spot is taken.
  Eigen::Vector2d Take(int stop, const std::vector<Eigen::Vector2d>& candidates, double from,
                       double to, const std::function<double(const Eigen::Vector2d&)>& room) {
    std::vector<Spot>& taken = spots_[stop];
    Eigen::Vector2d best = candidates.front();
    double best_score = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& c : candidates) {
      double clearance = std::numeric_limits<double>::infinity();
      for (const Spot& s : taken) {
        if (s.to > from && s.from < to) clearance = std::min(clearance, (s.at - c).norm());
      }
      const double score = std::min(clearance - spacing_, room(c));
      if (score > best_score) best = c, best_score = score;
      if (score >= 0) break;
    }
    taken.push_back({best, from, to});
    return best;
  }

 private:
  struct Spot {
    Eigen::Vector2d at;
    double from, to;
  };
  double spacing_;
  std::map<int, std::vector<Spot>> spots_;
};

// Whether a body of `radius` at p would touch the site's structure.
bool InStructure(const SiteLayout& layout, const Eigen::Vector2d& p, double radius) {
  for (const WorldBox& b : layout.boxes) {
    if (p.x() > b.min.x() - radius && p.x() < b.max.x() + radius && p.y() > b.min.y() - radius &&
        p.y() < b.max.y() + radius) {
      return true;
    }
  }
  return false;
}

// Where someone at p, on one side of an aisle's centre `node` (across it: `across`), stands to
// look at the shelf on that side: a short step from its face, out of the way of people walking
// by. p itself if no structure is within reach on that side.
Eigen::Vector2d BesideStructure(const SiteLayout& layout, const Eigen::Vector2d& p,
                                const Eigen::Vector2d& node, const Eigen::Vector2d& across,
                                double radius) {
  constexpr double kReach = 1.6, kStep = 0.05, kFromFace = 0.2;
  const Eigen::Vector2d side = (p - node).dot(across) >= 0 ? across : (-across).eval();
  for (double d = kStep; d <= kReach; d += kStep) {
    if (InStructure(layout, p + d * side, radius + kFromFace)) return p + (d - kStep) * side;
  }
  return p;
}

// Where someone who walked from `from` to `arrived` (their lane spot at the stop node `node`)
// could stand: beside the shelf on their side, then across the aisle, then steps back along the
// way they came on either side.
std::vector<Eigen::Vector2d> SpotsAtStop(const SiteLayout& layout, const Eigen::Vector2d& from,
                                         const Eigen::Vector2d& node,
                                         const Eigen::Vector2d& arrived, double spacing,
                                         double radius) {
  const double walked = (node - from).norm();
  const Eigen::Vector2d back =
      walked > 1e-6 ? ((from - node) / walked).eval() : Eigen::Vector2d::Zero();
  const Eigen::Vector2d across(-back.y(), back.x());
  const Eigen::Vector2d mirrored = node - (arrived - node);
  const auto beside = [&](const Eigen::Vector2d& p) {
    return BesideStructure(layout, p, node, across, radius);
  };
  std::vector<Eigen::Vector2d> spots = {beside(arrived), beside(mirrored)};
  for (int k = 1; k <= 4 && k * spacing < walked - 0.2; ++k) {
    spots.push_back(beside(arrived + k * spacing * back));
    spots.push_back(beside(mirrored + k * spacing * back));
  }
  return spots;
}

// v, its length cut by `by` (the zero vector if it is not longer).
Eigen::Vector2d Shortened(const Eigen::Vector2d& v, double by) {
  const double norm = v.norm();
  return norm > by ? (v * (1.0 - by / norm)).eval() : Eigen::Vector2d::Zero().eval();
}

// A person's trajectory as it is walked: where they are and when. They keep clear of the people
// in `space` (those simulated before them) by stepping aside from the line they mean to walk.
struct Walker {
  PersonTrack& person;
  double t;
  Eigen::Vector2d position;
  double sample_s;
  const CrowdSpace* space = nullptr;  // the people simulated before them
  const SiteLayout* layout = nullptr;
  const CrowdConfig* config = nullptr;
  Eigen::Vector2d aside = Eigen::Vector2d::Zero();  // position minus where the line has them

  // To `target` at `speed` m/s, sampled every sample_s (at least one sample).
  void WalkTo(const Eigen::Vector2d& target, double speed) {
    const Eigen::Vector2d from = position - aside;
    const double length = (target - from).norm();
    const Eigen::Vector2d along =
        length > 1e-9 ? ((target - from) / length).eval() : Eigen::Vector2d::UnitX();
    double walked = 0.0;
    do {
      const double next = std::min(length, walked + speed * sample_s);
      const auto line = [&](double ahead) {
        return (from + along * std::min(length, next + speed * ahead)).eval();
      };
      Dodge(line, Eigen::Vector2d(-along.y(), along.x()), t + sample_s);
      t += sample_s;
      walked = next;
      position = line(0.0) + aside;
      person.points.push_back({t, position.x(), position.y()});
    } while (walked < length);
  }
  // Standing for `dwell` seconds, shifting a little; a sidestep still left is taken back first.
  void Stand(double dwell) {
    const Eigen::Vector2d spot = position - aside;
    for (double s = sample_s; s <= dwell; s += sample_s) {
      aside = Shortened(aside, 0.1);
      position = spot + aside;
      person.points.push_back({t + s, position.x() + 0.03 * std::sin(s), position.y()});
    }
    t += dwell;
  }

 private:
  // Whether keeping `a` aside of the line over the next 2 s touches the structure.
  bool WalksIntoStructure(const std::function<Eigen::Vector2d(double)>& line,
                          const Eigen::Vector2d& a) const {
    for (double ahead : {0.0, 1.0, 2.0}) {
      if (InStructure(*layout, line(ahead) + a, person.radius)) return true;
    }
    return false;
  }
  // Sets `aside` for the next sample at t1, where `line(s)` is where the line has them s seconds
  // after it: the current sidestep eased back towards the line if that leaves room, else the
  // sidestep (along `left`) with the most room. Stopping would not help: the people simulated
  // before them do not see them, and walk on into whoever stands in their way.
  void Dodge(const std::function<Eigen::Vector2d(double)>& line, const Eigen::Vector2d& left,
             double t1) {
    constexpr double kEase = 0.03, kStep = 0.04;  // m per sample: under walking pace either way
    const Eigen::Vector2d eased = Shortened(aside, kEase);
    if (config->passing_gap_m <= 0) {
      aside = WalksIntoStructure(line, eased) ? Shortened(eased, 3 * kStep) : eased;
      return;
    }
    const auto room = [&](const Eigen::Vector2d& a) {
      double r = std::numeric_limits<double>::infinity();
      for (double ahead : {0.0, 1.0, 2.0}) {
        r = std::min(r, space->Clearance(t1 + ahead, line(ahead) + a, person.radius));
      }
      return r;
    };
    // Back towards the line if no sidestep keeps out of the structure (the line does).
    Eigen::Vector2d best = Shortened(eased, 3 * kStep);
    double best_room = -std::numeric_limits<double>::infinity();
    for (int k : {0, -1, 1, -2, 2, -3, 3}) {  // nearest the eased sidestep first
      const Eigen::Vector2d a = eased + k * kStep * left;
      if (std::abs(a.dot(left)) > config->max_sidestep_m || WalksIntoStructure(line, a)) continue;
      const double r = room(a);
      if (r >= config->passing_gap_m) {
        aside = a;
        return;
      }
      if (r > best_room) best = a, best_room = r;
    }
    aside = best;
  }
};

// `walker`, at the stop node `stop` by way of `came_from`, stands `dwell` seconds at a free
// spot there and walks back into their lane.
void StayAtStop(Walker& walker, StopSpots& stop_spots, int stop, const Eigen::Vector2d& came_from,
                double dwell, double speed) {
  const SiteLayout& layout = *walker.layout;
  const double radius = walker.person.radius;
  const Eigen::Vector2d lane = walker.position - walker.aside;  // where their way ended
  const Eigen::Vector2d spot =
      stop_spots.Take(stop,
                      SpotsAtStop(layout, came_from, layout.nodes[static_cast<size_t>(stop)], lane,
                                  walker.config->personal_space_m, radius),
                      walker.t, walker.t + dwell + 8.0, [&](const Eigen::Vector2d& candidate) {
                        return walker.space->ClearanceOver(walker.t + 4.0, walker.t + dwell + 4.0,
                                                           candidate, radius);
                      });
  walker.aside.setZero();  // to the spot from where they are
  if (spot != walker.position) walker.WalkTo(spot, speed);
  walker.Stand(dwell);
  // Back into the lane they came by, so the way on does not cut a shelf corner.
  if (spot != lane) walker.WalkTo(lane, speed);
}

}  // namespace

std::vector<PersonTrack> SimulateCrowd(const SiteLayout& layout, double t0, double t1,
                                       const std::string& timezone, const CrowdConfig& c,
                                       unsigned seed) {
  const date::time_zone* zone = nullptr;
  try {
    zone = date::locate_zone(timezone);
  } catch (const std::exception&) {
    throw InvalidInput("unknown time zone '" + timezone + "'");
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::discrete_distribution<int> pick_node(layout.attraction.begin(), layout.attraction.end());
  // Its own stream, so adding what people carry did not move anyone's routine.
  std::mt19937 carry_rng(seed ^ 0x5bd1e995u);
  std::mt19937 build_rng(seed ^ 0x27d4eb2fu);  // and so did children, builds and clothes
  std::deque<PersonTrack> simulated;           // in order of arrival; stays put for `space`
  CrowdSpace space;
  StopSpots stop_spots(c.personal_space_m);
  // Arrivals minute by minute; people who arrived up to an hour before t0 may still be inside.
  const double start = t0 - 3600.0;
  for (double minute = start; minute < t1; minute += 60.0) {
    space.ForgetBefore(minute);  // everyone from now on arrives later
    const LocalTime local = Local(zone, minute);
    const double rate =
        layout.arrivals_per_hour * layout.Busyness(local.weekday, local.hour) / 60.0;
    std::poisson_distribution<int> arrivals(rate);
    for (int a = arrivals(rng); a > 0; --a) {
      PersonTrack& p = simulated.emplace_back();
      DrawBody(rng, build_rng, p);
      const double carry = unit(carry_rng);
      if (carry < layout.trolley_share) {
        p.carrying = Carrying::kTrolley;
      } else if (carry < layout.trolley_share + layout.luggage_share) {
        p.carrying = Carrying::kLuggage;
      }
      const double speed = c.min_speed + (c.max_speed - c.min_speed) * unit(rng);
      const double offset = c.lane_offset_m * (2 * unit(rng) - 1);
      double t = minute + 60.0 * unit(rng);
      const size_t door =
          static_cast<size_t>(unit(rng) * static_cast<double>(layout.entrances.size()));
      const int entrance = layout.entrances[std::min(door, layout.entrances.size() - 1)];
      std::vector<int> stops;
      const int n = c.min_stops + static_cast<int>(unit(rng) * (c.max_stops - c.min_stops + 1));
      for (int k = 0; k < n; ++k) stops.push_back(pick_node(rng));
      stops.push_back(entrance);
      int at = entrance;
      Walker walker{p,       t, layout.nodes[static_cast<size_t>(entrance)], c.sample_s, &space,
                    &layout, &c};
      p.points.push_back({t, walker.position.x(), walker.position.y()});
      for (int stop : stops) {
        const std::vector<int> path = ShortestPath(layout, at, stop);
        Eigen::Vector2d came_from = walker.position;
        for (size_t k = 1; k < path.size(); ++k) {
          came_from = layout.nodes[static_cast<size_t>(path[k - 1])];
          const Eigen::Vector2d to = layout.nodes[static_cast<size_t>(path[k])];
          const Eigen::Vector2d along = (to - came_from).normalized();
          walker.WalkTo(to + offset * Eigen::Vector2d(-along.y(), along.x()), speed);
        }
        at = stop;
        if (stop == entrance) continue;
        const double dwell = c.min_dwell_s + (c.max_dwell_s - c.min_dwell_s) * unit(rng);
        StayAtStop(walker, stop_spots, stop, came_from, dwell, speed);
      }
      space.Add(p);
    }
  }
  std::vector<PersonTrack> people;
  for (PersonTrack& p : simulated) {
    if (p.points.back().t < t0 || p.points.front().t >= t1) continue;
    people.push_back(std::move(p));
    people.back().id = static_cast<int>(people.size());
  }
  return people;
}

const char* ToString(Carrying c) {
  switch (c) {
    case Carrying::kTrolley:
      return "trolley";
    case Carrying::kLuggage:
      return "luggage";
    case Carrying::kNothing:
      break;
  }
  return "nothing";
}

namespace {

// A box over a rectangle of `along` x `across` metres centred at c, turned to `heading`.
WorldBox TurnedBox(const Eigen::Vector2d& c, double heading, double along, double across, double z0,
                   double z1, float intensity) {
  WorldBox box{{c.x() - 0.5 * along, c.y() - 0.5 * across, z0},
               {c.x() + 0.5 * along, c.y() + 0.5 * across, z1},
               intensity,
               false};
  box.yaw = heading;
  return box;
}

}  // namespace

World WorldAt(const SiteLayout& layout, const std::vector<PersonTrack>& people, double t) {
  constexpr double kStep = 1.1;  // s per gait cycle
  World w;
  w.boxes = layout.boxes;
  for (const PersonTrack& p : people) {
    if (p.points.empty() || t < p.points.front().t || t > p.points.back().t) continue;
    const auto it = std::lower_bound(p.points.begin(), p.points.end(), t,
                                     [](const TruthPoint& q, double v) { return q.t < v; });
    const auto b_it = it == p.points.end() ? p.points.end() - 1 : it;
    const auto a_it = b_it == p.points.begin() ? b_it : b_it - 1;
    const TruthPoint& a = *a_it;
    const TruthPoint& b = *b_it;
    const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
    const Eigen::Vector2d at(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
    // Facing where they last walked (standing people keep their heading).
    double heading = 0.0, speed = 0.0;
    for (auto k = b_it; k != p.points.begin(); --k) {
      const auto& q0 = *(k - 1);
      const auto& q1 = *k;
      const double dx = q1.x - q0.x, dy = q1.y - q0.y;
      if (dx * dx + dy * dy > 1e-4) {
        heading = std::atan2(dy, dx);
        if (k == b_it) speed = std::hypot(dx, dy) / std::max(1e-6, q1.t - q0.t);
        break;
      }
      if (b_it - k > 240) break;
    }
    const double swing = speed > 0.3 ? 0.3 * std::sin(2 * M_PI * t / kStep) : 0.0;
    BodyPose pose;
    pose.heading = heading;
    pose.stance = (speed > 0.3 ? 0.2 : 0.24) * p.height / 1.75;
    pose.swing = swing * p.height / 1.75;
    pose.pushing = p.carrying == Carrying::kTrolley;
    WorldPerson body = PersonWithBody(p.id, at.x(), at.y(), p.radius, p.height, pose);
    body.legs_reflectivity = p.clothes.legs;
    body.torso_reflectivity = p.clothes.torso;
    body.arms_reflectivity = p.clothes.arms;
    body.head_reflectivity = p.clothes.head;
    w.people.push_back(body);
    const Eigen::Vector2d forward(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d left(-forward.y(), forward.x());
    if (p.carrying == Carrying::kTrolley) {
      w.boxes.push_back(TurnedBox(at + 0.8 * forward, heading, 0.9, 0.55, 0.1, 1.0, 90.0f));
    } else if (p.carrying == Carrying::kLuggage) {
      w.boxes.push_back(
          TurnedBox(at - 0.55 * forward + 0.15 * left, heading, 0.4, 0.25, 0.05, 0.7, 40.0f));
    }
  }
  return w;
}

}  // namespace cleanmap::sim
