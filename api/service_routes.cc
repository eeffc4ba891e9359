#include "api/json_body.h"
#include "api/problem_types.h"
#include "api/routes.h"
#include "common/errors.h"

namespace cleanmap::api {

void AddServiceRoutes(Router& router, ApiContext& context) {
  router.Add({"GET", "/healthz", {}, 0, [](const ApiRequest&) {
                return JsonResponse({{"status", "ok"}});
              }});
  router.Add({"GET", "/readyz", {}, 0, [&context](const ApiRequest&) {
                try {
                  context.store.CheckWritable();
                  context.ingest.CheckDetectors();  // loaded once; a frame would need them
                } catch (const std::exception& e) {
                  return Problem(503, "Not ready", e.what(), "", "not-ready");
                }
                return JsonResponse({{"status", "ready"}});
              }});
  router.Add({"GET", "/metrics", kReaders, 0, [&context](const ApiRequest&) {
                ApiResponse r;
                r.content_type = "text/plain; version=0.0.4; charset=utf-8";
                r.body = context.metrics.RenderPrometheus();
                return r;
              }});
  // A problem's `type` dereferences to what it means (RFC 9457 section 3.1.1).
  router.Add({"GET", "/api/v1/problems/{type}", {}, 0, [](const ApiRequest& r) {
                const std::string& name = r.path_params.at("type");
                const ProblemType* type = FindProblemType(name);
                if (type == nullptr) throw NotFound("no problem type '" + name + "'");
                return JsonResponse({{"type", ProblemTypeUri(type->name)},
                                     {"status", type->status},
                                     {"title", type->title},
                                     {"description", type->description}});
              }});
  router.Add({"GET", "/api/v1/openapi.yaml", {}, 0, [](const ApiRequest&) {
                ApiResponse r;
                r.content_type = "application/yaml";
                r.body = kOpenApiYaml;
                return r;
              }});
}

}  // namespace cleanmap::api
