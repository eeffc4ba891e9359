// The tablet page end to end: a real `cleanmap serve` with the page, seeded with a simulated
// supermarket Monday (a static map built by OctoMap from the shelves, three missions with the
// simulator's people, dirt spots, two zones), driven in headless Chromium by tablet.mjs
// (playwright-core). Screenshots land in the build folder under web_screenshots/.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>

#include "api/auth.h"
#include "maps/static_map.h"
#include "mapstore/map_store.h"
#include "sim/crowd.h"
#include "sim/site_layout.h"
#include "tests/testing/node_script.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome

// Points on the faces of the layout's boxes within range of the robot, for the OctoMap.
std::vector<Eigen::Vector3f> VisibleBoxPoints(const sim::SiteLayout& layout,
                                              const Eigen::Vector2d& robot) {
  std::vector<Eigen::Vector3f> points;
  for (const sim::WorldBox& box : layout.boxes) {
    for (double x = box.min.x(); x <= box.max.x(); x += 0.1) {
      for (double y : {box.min.y(), box.max.y()}) {
        if ((Eigen::Vector2d(x, y) - robot).norm() < 10) points.emplace_back(x, y, 0.5f);
      }
    }
    for (double y = box.min.y(); y <= box.max.y(); y += 0.1) {
      for (double x : {box.min.x(), box.max.x()}) {
        if ((Eigen::Vector2d(x, y) - robot).norm() < 10) points.emplace_back(x, y, 0.5f);
      }
    }
  }
  return points;
}

void Seed(const std::string& db, std::string* viewer, std::string* op) {
  mapstore::MapStoreConfig config;
  config.path = db;
  mapstore::MapStore store(config);
  const sim::SiteLayout shop = sim::MakeSiteLayout("supermarket");
  store.CreateSite({"shop", "Supermarket", "Europe/Rome", 0.2, 60});
  // A site with half-hour slots: the page must ask for its slots as it labels them.
  store.CreateSite({"vending", "Vending hall", "Europe/Rome", 0.2, 30});
  store.PutZone("shop", {"entrance", {{0, 0}, {shop.width / 2, 0}, {shop.width / 2, 8}, {0, 8}}});
  store.PutZone("shop", {"back",
                         {{0, shop.depth - 8},
                          {shop.width, shop.depth - 8},
                          {shop.width, shop.depth},
                          {0, shop.depth}}});
  const auto people =
      sim::SimulateCrowd(shop, kMonday + 9 * 3600, kMonday + 19 * 3600, "Europe/Rome", {}, 3);
  maps::StaticMapConfig map_config;
  maps::OccupancyBuilder builder(map_config);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int n = 0;
  for (double hour : {10.0, 13.0, 18.0}) {
    const double t0 = kMonday + hour * 3600 + 300, t1 = t0 + 1200;
    maps::MissionData m;
    m.mission = {"shop-" + std::to_string(n++), "shop", "flobot-1", t0, t1, true};
    // The robot drives the layout's cleaning loop once.
    const auto& route = shop.robot_route;
    for (double t = t0; t <= t1; t += 2) {
      const double s = (t - t0) / (t1 - t0) * static_cast<double>(route.size());
      const size_t k = static_cast<size_t>(s) % route.size();
      const Eigen::Vector2d p =
          route[k] + (s - std::floor(s)) * (route[(k + 1) % route.size()] - route[k]);
      m.poses.push_back({t, p.x(), p.y(), 0});
      // Dirt near the entrance, seen as the robot passes.
      const bool spill = (p - Eigen::Vector2d(6, 3)).norm() < 2.5;
      m.dirt.push_back({t, p.x(), p.y(), spill ? 8.0 : 1.0 + u(rng), spill});
      if (n == 1 && static_cast<int64_t>(t - t0) % 20 == 0) {
        builder.AddScan(VisibleBoxPoints(shop, p), Eigen::Vector3d(p.x(), p.y(), 0.5));
      }
    }
    for (const auto& person : people) {
      maps::Track track{std::to_string(person.id), {}};
      for (const auto& q : person.points) {
        if (q.t >= t0 && q.t <= t1) track.points.push_back({q.t, q.x, q.y});
      }
      if (track.points.size() >= 2) m.tracks.push_back(std::move(track));
    }
    store.ImportMission(m);
  }
  // The background for the page, put after the missions (their footprints stay as computed).
  store.PutStaticMap("shop", builder.Project(0.2));
  *viewer = "viewer-secret-0123456789";
  *op = "operator-secret-0123456789";
  store.CreateToken({"tablet", "viewer", api::HashToken(*viewer), 0, false, "", {}});
  store.CreateToken({"operator", "operator", api::HashToken(*op), 0, false, "", {}});
}

TEST(TabletBrowserTest, OperatorsWorkTheSiteInARealBrowser) {
  const std::string source = testing::SourceDir();
  const std::string script = source + "/tests/web/tablet.mjs";
  ASSERT_TRUE(std::filesystem::exists(source + "/tests/web/node_modules/playwright-core"))
      << "playwright-core is missing: scripts/test.sh installs it (npm install in tests/web)";
  ASSERT_TRUE(std::filesystem::exists("/usr/bin/chromium"))
      << "chromium is missing: scripts/install-deps.sh --browser installs it";
  testing::TempDir dir("tablet_browser");
  std::string viewer, op;
  Seed(dir.File("map.db"), &viewer, &op);
  testing::ServerProcess server(dir.File("map.db"), {"--web", source + "/web"});
  const char* binary_dir = std::getenv("CLEANMAP_BINARY_DIR");
  const std::string shots = std::string(binary_dir ? binary_dir : "build") + "/web_screenshots";
  std::filesystem::create_directories(shots);
  std::string output;
  const int status = testing::RunCommand(
      "CLEANMAP_URL=http://127.0.0.1:" + std::to_string(server.port()) + " VIEWER_TOKEN=" + viewer +
          " OPERATOR_TOKEN=" + op + " SCREENSHOT_DIR=" + shots + " node " + script,
      &output);
  std::cout << output;
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("all checks passed"), std::string::npos);
}

}  // namespace
}  // namespace cleanmap
