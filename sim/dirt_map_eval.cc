#include "sim/dirt_map_eval.h"

#include <algorithm>
#include <cmath>

#include "missionlog/csv_table.h"

namespace cleanmap::sim {

double DirtMapEval::false_dirty_fraction() const {
  return cells_observed ? static_cast<double>(false_dirty_cells) / cells_observed : 0.0;
}
double DirtMapEval::spill_recall() const {
  return spills_seen ? static_cast<double>(spills_found) / spills_seen : 0.0;
}
double DirtMapEval::spots_per_spill() const {
  return spills_seen ? static_cast<double>(dirt_spots) / spills_seen : 0.0;
}

void DirtMapEval::Add(const DirtMapEval& o) {
  cells_observed += o.cells_observed;
  dirty_cells += o.dirty_cells;
  false_dirty_cells += o.false_dirty_cells;
  spills += o.spills;
  spills_seen += o.spills_seen;
  spills_found += o.spills_found;
  dirt_spots += o.dirt_spots;
  spots_on_spills += o.spots_on_spills;
  missed.insert(missed.end(), o.missed.begin(), o.missed.end());
}

std::vector<TrueSpill> ReadTrueSpills(const missionlog::MissionLog& log) {
  const auto table = missionlog::CsvTable::ReadFile((log.dir / "truth" / "dirt.csv").string());
  std::vector<TrueSpill> spills;
  for (size_t r = 0; r < table.row_count(); ++r) {
    spills.push_back({table.Number(r, 0), table.Number(r, 1), table.Number(r, 2),
                      table.Number(r, 3), table.Number(r, 4)});
  }
  return spills;
}

bool SpillWasSeen(const missionlog::MissionLog& log, const TrueSpill& s,
                  const DirtMapEvalConfig& c) {
  return s.t_cleaned <= log.info.end_t &&
         s.t_cleaned - std::max(s.t_appear, log.info.start_t) > c.min_seen_s;
}

namespace {

bool Near(const TrueSpill& s, double x, double y, double margin) {
  return std::hypot(x - s.x, y - s.y) <= s.radius + margin;
}

}  // namespace

DirtMapEval EvaluateDirtMap(const missionlog::MissionLog& log, const maps::TiledLayer& state,
                            const geometry::GridGeometry& g, std::span<const Eigen::Vector2d> spots,
                            const DirtMapEvalConfig& c) {
  std::vector<TrueSpill> present;  // on the floor at some time of the mission
  DirtMapEval e;
  std::vector<TrueSpill> seen;
  for (const TrueSpill& s : ReadTrueSpills(log)) {
    if (s.t_appear < log.info.end_t && s.t_cleaned > log.info.start_t) present.push_back(s);
    if (SpillWasSeen(log, s, c)) seen.push_back(s);
  }
  e.spills = static_cast<int>(present.size());
  e.spills_seen = static_cast<int>(seen.size());
  std::vector<bool> found(seen.size(), false);
  for (const auto& [t, tile] : state.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      const double v = tile[static_cast<size_t>(k)];
      if (std::isnan(v)) continue;
      ++e.cells_observed;
      if (v != 1.0) continue;
      ++e.dirty_cells;
      const geometry::Position p =
          g.CellCentre({t.ti * geometry::kTileCells + k % geometry::kTileCells,
                        t.tj * geometry::kTileCells + k / geometry::kTileCells});
      bool near_any = false;
      for (const TrueSpill& s : present) near_any |= Near(s, p.x, p.y, c.margin_m);
      e.false_dirty_cells += !near_any;
      for (size_t i = 0; i < seen.size(); ++i) {
        if (Near(seen[i], p.x, p.y, c.margin_m)) found[i] = true;
      }
    }
  }
  e.spills_found = static_cast<int>(std::count(found.begin(), found.end(), true));
  for (size_t i = 0; i < seen.size(); ++i) {
    if (!found[i]) e.missed.push_back(seen[i]);
  }
  e.dirt_spots = static_cast<int>(spots.size());
  for (const Eigen::Vector2d& spot : spots) {
    bool on = false;
    for (const TrueSpill& s : present) on |= Near(s, spot.x(), spot.y(), c.margin_m);
    e.spots_on_spills += on;
  }
  return e;
}

}  // namespace cleanmap::sim
