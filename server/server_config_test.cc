#include "server/server_config.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/errors.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::server {
namespace {

class ServerConfigTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    const std::string path = dir_.File("config.json");
    std::ofstream(path) << text;
    return path;
  }
  std::string ErrorOf(const std::string& text) {
    ServerConfig c;
    try {
      ApplyConfigFile(Write(text), &c);
      ValidateConfig(c);
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir dir_{"config_test"};
};

TEST_F(ServerConfigTest, MapsKeysOntoComponentConfigs) {
  ServerConfig c;
  ApplyConfigFile(Write(R"({"http": {"port": 9090, "threads": 4, "bind": "0.0.0.0"},
                            "api": {"max_body_bytes": 2048},
                            "store": {"synchronous_full": false},
                            "human_layers": {"footprint_radius_m": 6.5}})"),
                  &c);
  ValidateConfig(c);
  EXPECT_EQ(c.http.port, 9090);
  EXPECT_EQ(c.http.threads, 4);
  EXPECT_EQ(c.http.bind, "0.0.0.0");
  EXPECT_EQ(c.api.max_body_bytes, 2048u);
  EXPECT_FALSE(c.store.synchronous_full);
  EXPECT_DOUBLE_EQ(c.store.human.footprint_radius_m, 6.5);
  EXPECT_EQ(c.http.read_timeout_s, 5);  // untouched defaults stay
}

TEST_F(ServerConfigTest, RejectsUnknownKeysWrongTypesAndRanges) {
  EXPECT_EQ(ErrorOf(R"({"htp": {}})"), "config: unknown section 'htp'");
  EXPECT_EQ(ErrorOf(R"({"http": {"prot": 1}})"), "config: unknown key http.prot");
  EXPECT_EQ(ErrorOf(R"({"http": {"port": "80"}})"), "config http.port must be an integer");
  EXPECT_EQ(ErrorOf(R"({"http": {"port": 70000}})"), "config http.port must be 0..65535");
  EXPECT_EQ(ErrorOf(R"({"human_layers": {"footprint_radius_m": -1}})"),
            "config human_layers.footprint_radius_m must be in (0, 200]");
  EXPECT_NE(ErrorOf("{nope").find("not valid JSON"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"lidar": {"ring_widths": [2, -1]}})"),
            "config lidar.ring_widths must hold positive numbers");
  EXPECT_EQ(ErrorOf(R"({"lidar": {"z_min": 3}})"), "config lidar.z_min must be below lidar.z_max");
  EXPECT_EQ(
      ErrorOf(R"({"http": {"port": 8081}, "lidar": {"ring_widths": [5, 5], "max_width": 1.2}})"),
      "");
}

}  // namespace
}  // namespace cleanmap::server
