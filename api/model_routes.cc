// The lidar classifier: which version is active, the stored versions and what online learning is
// doing; operators may switch versions (0 is the model shipped in data/).
#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

json ModelsToJson(ApiContext& context) {
  const int64_t active = context.ingest.lidar_models().active_version();
  json versions = json::array();
  versions.push_back({{"version", 0},
                      {"active", active == 0},
                      {"source", "shipped"},
                      {"model", context.ingest.config().lidar.model_path}});
  for (const auto& m : context.store.ListModels(pipeline::kLidarModelKind)) {
    json v = {{"version", m.version},
              {"active", m.version == active},
              {"created", FormatRfc3339(m.created_at)}};
    const json metadata = json::parse(m.metadata, nullptr, false);
    if (metadata.is_object()) v.update(metadata);
    versions.push_back(v);
  }
  const pipeline::LearningStatus s = context.ingest.learner().Status();
  json rounds = json::array();
  for (const auto& round : s.rounds) {
    rounds.push_back({{"round", round.round},
                      {"train_samples", round.train_samples},
                      {"holdout_samples", round.holdout_samples},
                      {"holdout_f1", round.holdout_f1},
                      {"previous_holdout_f1", round.active_holdout_f1},
                      {"accepted", round.activate}});
  }
  return {{"kind", pipeline::kLidarModelKind},
          {"active_version", active},
          {"versions", versions},
          {"online_learning",
           {{"enabled", s.enabled},
            {"rounds_done", s.rounds_done},
            {"max_rounds", s.max_rounds},
            {"round_positives", s.round_positives},
            {"round_negatives", s.round_negatives},
            {"train_samples", s.train_samples},
            {"holdout_samples", s.holdout_samples},
            {"training", s.training},
            {"last_error", s.last_error.empty() ? json(nullptr) : json(s.last_error)},
            {"rounds", rounds}}}};
}

}  // namespace

void AddModelRoutes(Router& router, ApiContext& context) {
  router.Add({"GET", "/api/v1/models/lidar", kReadersAndRobots, 0,
              [&context](const ApiRequest&) { return JsonResponse(ModelsToJson(context)); }});
  router.Add(
      {"POST", "/api/v1/models/lidar/active", kOperators, 0, [&context](const ApiRequest& r) {
         const json body = ParseJsonBody(r);
         if (!body.is_object() || !body.contains("version") ||
             !body["version"].is_number_integer() || body["version"].get<int64_t>() < 0) {
           throw InvalidInput("/version must be a model version (0: the shipped model)");
         }
         context.ingest.lidar_models().Activate(body["version"].get<int64_t>());
         return JsonResponse(ModelsToJson(context));
       }});
}

}  // namespace cleanmap::api
