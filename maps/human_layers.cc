#include "maps/human_layers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "maps/static_map.h"

namespace cleanmap::maps {
namespace {

// Remembers the current slot piece so consecutive samples do not query the time zone again.
class SlotCursor {
 public:
  explicit SlotCursor(const SlotScheme& slots) : slots_(slots) {}
  int At(double t, double* piece_end) {
    if (!(t >= begin_ && t < end_)) {
      slot_ = slots_.SlotAt(t);
      begin_ = t;
      end_ = slots_.NextBoundary(t);
    }
    *piece_end = end_;
    return slot_;
  }

 private:
  const SlotScheme& slots_;
  double begin_ = std::numeric_limits<double>::infinity();
  double end_ = -std::numeric_limits<double>::infinity();
  int slot_ = 0;
};

// Adds to cells of one layer, keeping the last tile so runs along a row stay cheap.
class CellAdder {
 public:
  explicit CellAdder(TiledLayer& layer) : layer_(layer) {}
  void Add(geometry::CellIndex c, double v) {
    const geometry::TileIndex t = geometry::GridGeometry::TileOf(c);
    if (tile_ == nullptr || !(t == tile_index_)) {
      tile_ = &layer_.MutableTile(t);
      tile_index_ = t;
    }
    (*tile_)[geometry::GridGeometry::OffsetInTile(c)] += v;
  }
  // Adds v to cells i0..i1 (inclusive) of row j.
  void AddRow(int32_t j, int32_t i0, int32_t i1, double v) {
    while (i0 <= i1) {
      const geometry::TileIndex t = geometry::GridGeometry::TileOf({i0, j});
      const int32_t tile_last = (t.ti + 1) * geometry::kTileCells - 1;
      const int32_t last = std::min(i1, tile_last);
      if (tile_ == nullptr || !(t == tile_index_)) {
        tile_ = &layer_.MutableTile(t);
        tile_index_ = t;
      }
      double* row = tile_->data() + geometry::GridGeometry::OffsetInTile({i0, j});
      for (int32_t k = 0; k <= last - i0; ++k) row[k] += v;
      if (last == std::numeric_limits<int32_t>::max()) break;
      i0 = last + 1;
    }
  }

 private:
  TiledLayer& layer_;
  Tile* tile_ = nullptr;
  geometry::TileIndex tile_index_;
};

geometry::Position Lerp(geometry::Position a, geometry::Position b, double f) {
  return {a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f};
}

}  // namespace

HumanLayerAccumulator::HumanLayerAccumulator(geometry::GridGeometry geometry, SlotScheme slots,
                                             HumanLayerConfig config)
    : geometry_(geometry), slots_(std::move(slots)), config_(config) {}

HumanSlotLayers& HumanLayerAccumulator::Slot(int slot) {
  if (slot != cached_slot_ || cached_layers_ == nullptr) {
    cached_layers_ = &layers_[slot];  // std::map nodes are stable
    cached_slot_ = slot;
  }
  return *cached_layers_;
}

const Pose* HumanLayerAccumulator::PoseAt(std::span<const Pose> robot, double t) const {
  auto next = std::upper_bound(robot.begin(), robot.end(), t,
                               [](double time, const Pose& q) { return time < q.t; });
  if (next == robot.end() && robot.size() >= 2 && t == robot.back().t) --next;
  if (next == robot.begin() || next == robot.end()) return nullptr;
  const Pose& at = *(next - 1);  // the footprint of [at.t, next.t) is the disc around `at`
  return next->t - at.t > config_.max_pose_gap_s ? nullptr : &at;
}

std::vector<bool> HumanLayerAccumulator::InFootprint(
    const std::vector<TrackPoint>& points, const std::vector<std::span<const Pose>>& robots) const {
  std::vector<bool> in(points.size(), robots.empty());
  if (robots.empty()) return in;
  const double r2 = config_.footprint_radius_m * config_.footprint_radius_m;
  for (size_t k = 0; k < points.size(); ++k) {
    const TrackPoint& p = points[k];
    for (const std::span<const Pose>& robot : robots) {
      const Pose* at = PoseAt(robot, p.t);
      if (at == nullptr) continue;
      const double dx = p.x - at->x, dy = p.y - at->y;
      if (dx * dx + dy * dy <= r2) {
        in[k] = true;
        break;
      }
    }
  }
  return in;
}

void HumanLayerAccumulator::AddTrack(const std::vector<TrackPoint>& points,
                                     std::span<const Pose> robot) {
  std::vector<std::span<const Pose>> robots;
  if (!robot.empty()) robots.push_back(robot);
  AddTrack(points, robots);
}

void HumanLayerAccumulator::AddTrack(const std::vector<TrackPoint>& points,
                                     const std::vector<std::span<const Pose>>& robots) {
  if (points.empty()) return;
  visits_.clear();
  SlotCursor cursor(slots_);
  double piece_end = 0.0;
  const std::vector<bool> in = InFootprint(points, robots);
  if (in.front()) {
    visits_.push_back({cursor.At(points.front().t, &piece_end),
                       geometry_.CellOf({points.front().x, points.front().y})});
  }
  for (size_t k = 1; k < points.size(); ++k) {
    const TrackPoint& p0 = points[k - 1];
    const TrackPoint& p1 = points[k];
    if (!in[k]) continue;
    const double dt = p1.t - p0.t;
    const geometry::Position a{p0.x, p0.y}, b{p1.x, p1.y};
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (!in[k - 1] || !(dt > 0.0) || dt > config_.max_track_gap_s ||
        length > config_.max_track_speed_mps * dt) {
      // Not interpolated: the person was not seen in between, but did enter b's cell.
      visits_.push_back({cursor.At(p1.t, &piece_end), geometry_.CellOf(b)});
      continue;
    }
    rasterised_track_seconds_ += dt;
    double t = p0.t;
    while (t < p1.t) {
      const int slot = cursor.At(t, &piece_end);
      const double end = std::min(piece_end, p1.t);
      const geometry::Position from = Lerp(a, b, (t - p0.t) / dt);
      const geometry::Position to = end < p1.t ? Lerp(a, b, (end - p0.t) / dt) : b;
      RasteriseSegment(slot, from, to, end - t);
      t = end;
    }
  }
  std::sort(visits_.begin(), visits_.end());
  visits_.erase(std::unique(visits_.begin(), visits_.end()), visits_.end());
  int slot = -1;
  CellAdder* adder = nullptr;
  std::optional<CellAdder> storage;
  for (const Visit& v : visits_) {
    if (v.slot != slot) {
      slot = v.slot;
      storage.emplace(Slot(slot).passes);
      adder = &*storage;
    }
    adder->Add(v.cell, 1.0);
  }
}

// Amanatides-Woo traversal: visits every cell the segment a->b crosses, giving each the share of
// dt proportional to the segment length inside it, and records the cells for `passes`.
void HumanLayerAccumulator::RasteriseSegment(int slot, geometry::Position a, geometry::Position b,
                                             double dt) {
  CellAdder person_seconds(Slot(slot).person_seconds);
  const double s = geometry_.cell_size();
  geometry::CellIndex cell = geometry_.CellOf(a);
  const geometry::CellIndex last = geometry_.CellOf(b);
  if (cell == last) {
    person_seconds.Add(cell, dt);
    visits_.push_back({slot, cell});
    return;
  }
  const double dx = b.x - a.x, dy = b.y - a.y;
  const int step_i = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int step_j = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameter (0..1 along the segment) at which the next vertical / horizontal cell edge is met.
  double next_x = step_i == 0 ? kInf : ((cell.i + (step_i > 0 ? 1 : 0)) * s - a.x) / dx;
  double next_y = step_j == 0 ? kInf : ((cell.j + (step_j > 0 ? 1 : 0)) * s - a.y) / dy;
  const double delta_x = step_i == 0 ? kInf : s / std::abs(dx);
  const double delta_y = step_j == 0 ? kInf : s / std::abs(dy);
  const int64_t max_steps = std::abs(int64_t{last.i} - cell.i) + std::abs(int64_t{last.j} - cell.j);
  double entered = 0.0;
  for (int64_t n = 0; n < max_steps; ++n) {
    const double exit = std::min({next_x, next_y, 1.0});
    person_seconds.Add(cell, dt * (exit - entered));
    visits_.push_back({slot, cell});
    entered = exit;
    if (next_x < next_y) {
      cell.i += step_i;
      next_x += delta_x;
    } else {
      cell.j += step_j;
      next_y += delta_y;
    }
  }
  // Whatever rounding left over belongs to the final cell, so the segment's time is conserved.
  person_seconds.Add(last, dt * (1.0 - entered));
  visits_.push_back({slot, last});
}

void HumanLayerAccumulator::AddFootprintPath(const std::vector<Pose>& poses) {
  SlotCursor cursor(slots_);
  std::map<int, TiledLayer> row_diffs;  // per slot
  // Consecutive intervals that stay within half a cell of one anchor and in one slot are stamped
  // once with their summed time: the same cells, a fraction of the work.
  bool pending = false;
  int pending_slot = 0;
  geometry::Position anchor;
  double pending_dt = 0.0;
  const double merge_radius2 = 0.25 * geometry_.cell_size() * geometry_.cell_size();
  auto flush = [&] {
    if (pending) {
      StampDisc(row_diffs[pending_slot], anchor, std::llround(pending_dt * 1e6));
    }
    pending = false;
  };
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const double t0 = poses[k].t, t1 = poses[k + 1].t;
    if (!(t1 > t0) || t1 - t0 > config_.max_pose_gap_s) continue;
    const geometry::Position p{poses[k].x, poses[k].y};
    double t = t0, piece_end = 0.0;
    while (t < t1) {
      const int slot = cursor.At(t, &piece_end);
      const double end = std::min(piece_end, t1);
      const double ddx = p.x - anchor.x, ddy = p.y - anchor.y;
      if (!pending || slot != pending_slot || ddx * ddx + ddy * ddy > merge_radius2) {
        flush();
        pending = true;
        pending_slot = slot;
        anchor = p;
        pending_dt = 0.0;
      }
      pending_dt += end - t;
      t = end;
    }
  }
  flush();
  IntegrateRowDiffs(row_diffs);
}

bool HumanLayerAccumulator::UseStaticMap(const StaticMap& map) {
  if (std::abs(map.cell_size - geometry_.cell_size()) > 1e-9 * geometry_.cell_size()) return false;
  visibility_.emplace(map, config_.footprint_radius_m);
  return true;
}

void HumanLayerAccumulator::FootprintRuns(geometry::Position centre, std::vector<CellRun>* runs) {
  if (visibility_) {
    const std::vector<CellRun>& visible = visibility_->VisibleRuns(geometry_.CellOf(centre));
    runs->insert(runs->end(), visible.begin(), visible.end());
    return;
  }
  const double s = geometry_.cell_size();
  const double r = config_.footprint_radius_m;
  const int32_t j0 = static_cast<int32_t>(std::ceil((centre.y - r) / s - 0.5));
  const int32_t j1 = static_cast<int32_t>(std::floor((centre.y + r) / s - 0.5));
  for (int32_t j = j0; j <= j1; ++j) {
    const double dy = (j + 0.5) * s - centre.y;
    const double half2 = r * r - dy * dy;
    if (half2 < 0.0) continue;
    const double half = std::sqrt(half2);
    // Cells whose centre (i + 0.5) * s lies in [x - half, x + half].
    const int32_t i0 = static_cast<int32_t>(std::ceil((centre.x - half) / s - 0.5));
    const int32_t i1 = static_cast<int32_t>(std::floor((centre.x + half) / s - 0.5));
    if (i1 >= i0) runs->push_back({j, i0, i1});
  }
}

void HumanLayerAccumulator::StampDisc(TiledLayer& row_diffs, geometry::Position centre,
                                      int64_t dt_us) {
  if (dt_us <= 0) return;
  runs_.clear();
  FootprintRuns(centre, &runs_);
  StampRuns(row_diffs, runs_, dt_us);
}

void HumanLayerAccumulator::StampRuns(TiledLayer& row_diffs, const std::vector<CellRun>& runs,
                                      int64_t dt_us) {
  if (dt_us <= 0) return;
  const double dt = static_cast<double>(dt_us);
  // Two adders on one layer: run starts and run ends each stay in their own tile column.
  CellAdder starts(row_diffs), ends(row_diffs);
  for (const CellRun& run : runs) {
    starts.Add({run.i_begin, run.j}, dt);
    ends.Add({run.i_end + 1, run.j}, -dt);
  }
}

namespace {

// Runs sorted by row then start, overlapping or touching ones merged: each cell once.
void MergeRuns(std::vector<CellRun>* runs) {
  std::sort(runs->begin(), runs->end(), [](const CellRun& a, const CellRun& b) {
    return a.j != b.j ? a.j < b.j : a.i_begin < b.i_begin;
  });
  size_t out = 0;
  for (size_t k = 0; k < runs->size(); ++k) {
    const CellRun& r = (*runs)[k];
    if (out > 0 && (*runs)[out - 1].j == r.j && r.i_begin <= (*runs)[out - 1].i_end + 1) {
      (*runs)[out - 1].i_end = std::max((*runs)[out - 1].i_end, r.i_end);
    } else {
      (*runs)[out++] = r;
    }
  }
  runs->resize(out);
}

}  // namespace

void HumanLayerAccumulator::AddFootprintPaths(const std::vector<std::span<const Pose>>& paths,
                                              double from, double to) {
  // In whole microseconds: the same stretch of time split at other robots' pose times stamps
  // exactly the same, so adding a robot changes nothing where it does not look.
  const auto us = [](double t) { return static_cast<int64_t>(std::llround(t * 1e6)); };
  std::vector<int64_t> times;
  for (const auto& path : paths) {
    for (const Pose& p : path) {
      if (p.t > from && p.t < to) times.push_back(us(p.t));
    }
  }
  if (std::isfinite(from)) times.push_back(us(from));
  if (std::isfinite(to)) times.push_back(us(to));
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  SlotCursor cursor(slots_);
  std::map<int, TiledLayer> row_diffs;  // per slot
  // Every interval between consecutive pose times of any robot: the union of the footprints of
  // the robots whose pose interval holds it.
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    const double t = static_cast<double>(times[k]) * 1e-6;
    runs_.clear();
    for (const auto& path : paths) {
      if (path.empty() || t >= path.back().t) continue;  // its last pose ends its path
      if (const Pose* at = PoseAt(path, t)) FootprintRuns({at->x, at->y}, &runs_);
    }
    if (runs_.empty()) continue;
    MergeRuns(&runs_);
    for (int64_t begin = times[k]; begin < times[k + 1];) {
      double piece_end = 0.0;
      const int slot = cursor.At(static_cast<double>(begin) * 1e-6, &piece_end);
      const int64_t end = std::max(begin + 1, std::min(us(piece_end), times[k + 1]));
      StampRuns(row_diffs[slot], runs_, end - begin);
      begin = end;
    }
  }
  IntegrateRowDiffs(row_diffs);
}

void HumanLayerAccumulator::IntegrateRowDiffs(const std::map<int, TiledLayer>& row_diffs) {
  for (const auto& [slot, diffs] : row_diffs) {
    // Tile columns present per tile row: runs never leave the band between its first and last.
    std::map<int32_t, std::pair<int32_t, int32_t>> bands;  // tj -> (min ti, max ti)
    for (const auto& [t, tile] : diffs.tiles()) {
      auto [it, inserted] = bands.try_emplace(t.tj, t.ti, t.ti);
      if (!inserted) {
        it->second.first = std::min(it->second.first, t.ti);
        it->second.second = std::max(it->second.second, t.ti);
      }
    }
    CellAdder observed(Slot(slot).observed_seconds);
    for (const auto& [tj, range] : bands) {
      for (int row = 0; row < geometry::kTileCells; ++row) {
        const int32_t j = tj * geometry::kTileCells + row;
        double running_us = 0.0;  // whole microseconds: exact in a double
        for (int32_t ti = range.first; ti <= range.second; ++ti) {
          const Tile* tile = diffs.FindTile({ti, tj});
          for (int col = 0; col < geometry::kTileCells; ++col) {
            if (tile != nullptr) running_us += (*tile)[row * geometry::kTileCells + col];
            if (running_us != 0.0) {
              observed.Add({ti * geometry::kTileCells + col, j}, running_us * 1e-6);
            }
          }
        }
      }
    }
  }
}

void HumanLayerAccumulator::AddObservedBox(geometry::CellIndex min, geometry::CellIndex max,
                                           double t0, double t1) {
  SlotCursor cursor(slots_);
  double t = t0, piece_end = 0.0;
  while (t < t1) {
    const int slot = cursor.At(t, &piece_end);
    const double end = std::min(piece_end, t1);
    CellAdder observed(Slot(slot).observed_seconds);
    for (int32_t j = min.j; j <= max.j; ++j) observed.AddRow(j, min.i, max.i, end - t);
    t = end;
  }
}

}  // namespace cleanmap::maps
