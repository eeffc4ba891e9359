#include "server/planning_commands.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "mapstore/planner.h"
#include "mapstore/time_format.h"
#include "server/command_line.h"

namespace cleanmap::server {

int EvalPresenceCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--site", "--holdout-days"});
  const int holdout_days = cl.Integer("--holdout-days", 3);
  if (holdout_days < 1 || holdout_days > 365) throw InvalidInput("--holdout-days must be 1..365");
  mapstore::MapStoreConfig config;
  config.path = cl.Required("--db");
  config.read_only = true;
  mapstore::MapStore store(config);
  const std::string site = cl.Required("--site");
  const mapstore::SiteModel model = mapstore::BuildSiteModel(store, site);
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
  const auto evaluations = mapstore::EvaluatePresenceModels(model, holdout_from);
  if (evaluations.empty()) {
    throw InvalidInput("no zone has samples both before and after " +
                       mapstore::FormatRfc3339(holdout_from));
  }
  auto error = [](const mapstore::PredictionError& e) {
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
  out << nlohmann::json{{"zones", evaluations.size()},
                        {"held_out_from", mapstore::FormatRfc3339(holdout_from)},
                        {"mean_rmse",
                         {{"static", rmse[0] / n},
                          {"histogram", rmse[1] / n},
                          {"fremen", rmse[2] / n}}},
                        {"best", names[best]}}
             .dump()
      << "\n";
  return 0;
}

}  // namespace cleanmap::server
