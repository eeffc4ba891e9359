// The floor-camera images a site opts in to keeping (maps::Site::floor_image_days; by default
// none is kept): a listing, each image's PNGs as the robot sent them, and deleting one. Operators
// only, and never cached: they may show people's feet.
#include <charconv>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

constexpr int kMaxListed = 1000;

// A decimal id of at most 18 digits, else `fallback` (an id no image has).
int64_t IdOf(const std::string& text, int64_t fallback) {
  int64_t id = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, id);
  if (ec != std::errc() || ptr != end || text.size() > 18 || id < 0) return fallback;
  return id;
}

int64_t ImageOf(const ApiRequest& r) { return IdOf(r.path_params.at("image"), -1); }

NotFound NoImage(const ApiRequest& r) {
  return NotFound("site '" + r.path_params.at("site") + "' keeps no floor image '" +
                      r.path_params.at("image") + "'",
                  "floor-image-not-found");
}

json ImageToJson(const std::string& site, const mapstore::FloorImageInfo& image, int days) {
  const std::string base = "/api/v1/sites/" + site + "/floor-images/" + std::to_string(image.id);
  return {{"id", image.id},
          {"mission", image.mission_id},
          {"t", FormatRfc3339(image.pose.t)},
          {"pose", {{"x", image.pose.x}, {"y", image.pose.y}, {"yaw", image.pose.yaw}}},
          {"color_bytes", image.color_bytes},
          {"depth_bytes", image.depth_bytes},
          {"expires", FormatRfc3339(image.pose.t + days * 86400.0)},
          {"color", base + "/color.png"},
          {"depth", base + "/depth.png"}};
}

int LimitOf(const ApiRequest& r) {
  const auto text = r.Query("limit");
  if (!text) return kMaxListed;
  const int64_t limit = IdOf(*text, 0);
  if (limit < 1 || limit > kMaxListed) {
    throw InvalidInput("limit must be an integer from 1 to " + std::to_string(kMaxListed));
  }
  return static_cast<int>(limit);
}

ApiResponse List(mapstore::MapStore& store, const ApiRequest& r) {
  const std::string& site_id = r.path_params.at("site");
  const maps::Site site = store.GetSite(site_id);
  const auto after_text = r.Query("after");
  const int64_t after = after_text ? IdOf(*after_text, -1) : 0;
  if (after < 0) throw InvalidInput("after must be an image id (a non-negative integer)");
  const int limit = LimitOf(r);
  const auto images = store.ListFloorImages(site_id, r.Query("mission"), after, limit);
  json listed = json::array();
  for (const auto& image : images) {
    listed.push_back(ImageToJson(site_id, image, site.floor_image_days));
  }
  const bool more = static_cast<int>(images.size()) == limit;
  ApiResponse response = JsonResponse({{"site", site_id},
                                       {"floor_image_days", site.floor_image_days},
                                       {"images", listed},
                                       {"next_after", more ? json(images.back().id) : json()}});
  response.headers.emplace_back("Cache-Control", "no-store");
  return response;
}

ApiResponse Png(mapstore::MapStore& store, const ApiRequest& r, mapstore::FloorImagePart part) {
  auto png = store.ReadFloorImage(r.path_params.at("site"), ImageOf(r), part);
  if (!png) throw NoImage(r);
  ApiResponse response;
  response.content_type = "image/png";
  response.body = *std::move(png);
  response.headers.emplace_back("Cache-Control", "no-store");
  return response;
}

}  // namespace

void AddFloorImageRoutes(Router& router, ApiContext& context) {
  mapstore::MapStore& store = context.store;
  router.Add({"GET", "/api/v1/sites/{site}/floor-images", kOperators, 0,
              [&store](const ApiRequest& r) { return List(store, r); }});
  router.Add(
      {"GET", "/api/v1/sites/{site}/floor-images/{image}/color.png", kOperators, 0,
       [&store](const ApiRequest& r) { return Png(store, r, mapstore::FloorImagePart::kColor); }});
  router.Add(
      {"GET", "/api/v1/sites/{site}/floor-images/{image}/depth.png", kOperators, 0,
       [&store](const ApiRequest& r) { return Png(store, r, mapstore::FloorImagePart::kDepth); }});
  router.Add({"DELETE", "/api/v1/sites/{site}/floor-images/{image}", kOperators, 0,
              [&store](const ApiRequest& r) {
                if (!store.DeleteFloorImage(r.path_params.at("site"), ImageOf(r))) {
                  throw NoImage(r);
                }
                ApiResponse response;
                response.status = 204;
                response.content_type.clear();
                return response;
              }});
}

}  // namespace cleanmap::api
