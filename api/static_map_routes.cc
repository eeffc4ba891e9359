// The site's static map (built with OctoMap from replayed and ingested lidar frames) as a PNG
// for the tablet page, +y up like the heatmaps, and its metadata.
#include "api/json_body.h"
#include "api/png_writer.h"
#include "api/routes.h"
#include "common/errors.h"

namespace cleanmap::api {
namespace {

maps::StaticMap RequireStaticMap(ApiContext& context, const std::string& site) {
  context.sites.Get(site);  // NotFound for an unknown site
  auto map = context.store.GetStaticMap(site);
  if (!map || map->width == 0)
    throw NotFound("site '" + site + "' has no static map yet", "static-map-not-found");
  return std::move(*map);
}

}  // namespace

void AddStaticMapRoutes(Router& router, ApiContext& context) {
  router.Add(
      {"GET", "/api/v1/sites/{site}/static-map.png", kReaders, 0, [&context](const ApiRequest& r) {
         const auto map = RequireStaticMap(context, r.path_params.at("site"));
         std::vector<uint8_t> indices(map.cells.size());
         for (int32_t row = 0; row < map.height; ++row) {
           const int32_t j = map.height - 1 - row;  // +y up: the top row is the last j
           for (int32_t i = 0; i < map.width; ++i) {
             const int8_t v = map.cells[static_cast<size_t>(j) * map.width + i];
             indices[static_cast<size_t>(row) * map.width + i] = v < 0 ? 0 : v == 0 ? 1 : 2;
           }
         }
         ApiResponse response;
         response.content_type = "image/png";
         response.body =
             EncodePalettePng(map.width, map.height, indices,
                              {{128, 128, 128, 0}, {255, 255, 255, 255}, {30, 30, 30, 255}});
         return response;
       }});
  router.Add(
      {"GET", "/api/v1/sites/{site}/static-map.json", kReaders, 0, [&context](const ApiRequest& r) {
         const auto map = RequireStaticMap(context, r.path_params.at("site"));
         int64_t occupied = 0, free = 0;
         for (int8_t v : map.cells) occupied += v > 0, free += v == 0;
         return JsonResponse({{"frame", "map"},
                              {"cell_size", map.cell_size},
                              {"origin", {map.i0 * map.cell_size, map.j0 * map.cell_size}},
                              {"width", map.width},
                              {"height", map.height},
                              {"occupied_cells", occupied},
                              {"free_cells", free},
                              {"png",
                               "static-map.png: unknown transparent, free white, occupied black, "
                               "+y up"}});
       }});
}

}  // namespace cleanmap::api
