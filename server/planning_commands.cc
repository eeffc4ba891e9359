#include "server/planning_commands.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "api/report_html.h"
#include "api/report_json.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "maps/local_time.h"
#include "mapstore/map_store.h"
#include "planning/cell_presence_layers.h"
#include "planning/mission_report.h"
#include "planning/planner.h"
#include "server/store_options.h"

namespace cleanmap::server {
namespace {

int EvalPresenceCommand(const CommandLine& cl, std::ostream& out) {
  const int holdout_days = cl.Integer("--holdout-days", 3);
  if (holdout_days < 1 || holdout_days > 365) throw InvalidInput("--holdout-days must be 1..365");
  mapstore::MapStore store(StoreConfig(cl, StoreAccess::kRead));
  const std::string site = cl.Required("--site");
  const planning::SiteModel model =
      planning::BuildSiteModel(store, site, planning::ZoneSamples::kIncluded);
  if (model.zones.empty()) {
    throw InvalidInput("site '" + site + "' has no zones: presence is evaluated per zone");
  }
  double last = -std::numeric_limits<double>::infinity();
  for (const auto& z : model.zones) {
    for (const auto& s : z.samples) last = std::max(last, s.t);
  }
  if (!std::isfinite(last)) throw InvalidInput("site '" + site + "' has no observed missions");
  // The held-out days: the last `holdout_days` whole days before the latest sample.
  const double holdout_from = std::floor(last / 86400.0 - holdout_days + 1) * 86400.0;
  const auto evaluations = planning::EvaluatePresenceModels(model, holdout_from);
  if (evaluations.empty()) {
    throw InvalidInput("no zone has samples both before and after " + FormatRfc3339(holdout_from));
  }
  auto error = [](const planning::PredictionError& e) {
    return nlohmann::json{{"mae", e.mae}, {"rmse", e.rmse}};
  };
  double rmse[3] = {0, 0, 0};
  for (const auto& e : evaluations) {
    out << nlohmann::json{{"zone", e.zone},
                          {"train_samples", e.scores.train_samples},
                          {"held_out_samples", e.scores.test_samples},
                          {"static", error(e.scores.static_mean)},
                          {"histogram", error(e.scores.histogram)},
                          {"fremen", error(e.scores.fremen)},
                          {"fremen_order", e.scores.fremen_order}}
               .dump()
        << "\n";
    rmse[0] += e.scores.static_mean.rmse;
    rmse[1] += e.scores.histogram.rmse;
    rmse[2] += e.scores.fremen.rmse;
  }
  const double n = static_cast<double>(evaluations.size());
  const char* names[3] = {"static", "histogram", "fremen"};
  const int best = static_cast<int>(std::min_element(rmse, rmse + 3) - rmse);
  // Per cell: each (mission, slot, cell) of the held-out days is one sample.
  const planning::CellPresenceEvaluation cells =
      planning::CellPresenceLayers(store).Evaluate(site, holdout_from);
  out << nlohmann::json{{"cells",
                         {{"held_out_samples", cells.scored_cells},
                          {"unseen_in_training", cells.unscored_cells},
                          {"static", error(cells.static_mean)},
                          {"histogram", error(cells.histogram)},
                          {"fremen", error(cells.fremen)},
                          {"best", error(cells.best)},
                          {"fremen_chosen_share", cells.fremen_chosen_share},
                          {"fremen_mean_order", cells.mean_order}}}}
             .dump()
      << "\n";
  out << nlohmann::json{{"zones", evaluations.size()},
                        {"held_out_from", FormatRfc3339(holdout_from)},
                        {"mean_rmse",
                         {{"static", rmse[0] / n},
                          {"histogram", rmse[1] / n},
                          {"fremen", rmse[2] / n}}},
                        {"best", names[best]}}
             .dump()
      << "\n";
  return 0;
}

int ReportCommand(const CommandLine& cl, std::ostream& out) {
  mapstore::MapStore store(StoreConfig(cl, StoreAccess::kRead));
  const std::string site_id = cl.Required("--site");
  const maps::Site site = store.GetSite(site_id);  // NotFound for an unknown site
  const std::string date_text = cl.Required("--date");
  const auto date = maps::ParseLocalDate(date_text);
  if (!date) throw InvalidInput("--date must be YYYY-MM-DD, got '" + date_text + "'");
  const double day_start = maps::LocalToUtc(site.timezone, *date, 0);
  const double day_end = maps::LocalToUtc(site.timezone, *date, 86400);
  const std::filesystem::path dir = cl.Required("--out");
  std::filesystem::create_directories(dir);
  auto write = [](const std::filesystem::path& path, const std::string& text) {
    // Written beside and renamed: a crash never leaves half a report behind.
    const auto partial = path.string() + ".partial";
    std::ofstream(partial, std::ios::binary) << text;
    std::filesystem::rename(partial, path);
  };
  std::vector<api::ReportIndexEntry> entries;
  for (const maps::Mission& m : store.ListMissions(site_id)) {
    if (!m.start_t || *m.start_t < day_start || *m.start_t >= day_end || !m.ended) continue;
    const auto report = planning::BuildMissionReport(store, m.id);
    write(dir / (m.id + ".json"), api::MissionReportToJson(report).dump(2) + "\n");
    write(dir / (m.id + ".html"), api::MissionReportHtml(store, report));
    entries.push_back(api::IndexEntryOf(report));
  }
  write(dir / "index.html", api::ReportIndexHtml(site, date_text, entries));
  const int reports = static_cast<int>(entries.size());
  out << nlohmann::json{{"site", site_id},
                        {"date", date_text},
                        {"reports", reports},
                        {"out", dir.string()}}
             .dump()
      << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> PlanningCommands() {
  const OptionSpec db = RequiredOption("--db", "the map store (SQLite file)");
  const OptionSpec site = RequiredOption("--site", "site id");
  return {
      {"eval-presence",
       "Per zone: error of the static, slot-histogram and FreMEn presence models on the last "
       "days, trained on the days before",
       {db, site, Option("--holdout-days", "days held out (default 3)")},
       "",
       EvalPresenceCommand},
      {"report",
       "Every mission of one local day as MISSION.html + MISSION.json, and an index.html",
       {db, site, RequiredOption("--date", "YYYY-MM-DD, site local"),
        RequiredOption("--out", "output folder")},
       "",
       ReportCommand},
  };
}

}  // namespace cleanmap::server
