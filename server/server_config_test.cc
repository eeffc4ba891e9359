#include "server/server_config.h"

#include <gtest/gtest.h>

#include <filesystem>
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
                            "human_layers": {"footprint_radius_m": 6.5},
                            "lidar": {"volume_frame": "sensor_axes", "min_thickness": 0.04,
                                      "ground": "pass_through", "join_rings": false,
                                      "ground_margin": 0.1, "upper_body_highest": 0,
                                      "min_body_separation": 0.4},
                            "tracker": {"stitching": false, "stitch_max_gap_s": 2.5,
                                        "duplicate_radius_m": 0.3}})"),
                  &c);
  ValidateConfig(c);
  EXPECT_EQ(c.http.port, 9090);
  EXPECT_EQ(c.http.threads, 4);
  EXPECT_EQ(c.http.bind, "0.0.0.0");
  EXPECT_EQ(c.api.max_body_bytes, 2048u);
  EXPECT_FALSE(c.store.synchronous_full);
  EXPECT_DOUBLE_EQ(c.store.human.footprint_radius_m, 6.5);
  // The reference detector, by three keys.
  EXPECT_EQ(c.pipeline.lidar.volume.frame, perception::VolumeFrame::kSensorAxes);
  EXPECT_FLOAT_EQ(c.pipeline.lidar.volume.min_thickness, 0.04f);
  EXPECT_EQ(c.pipeline.lidar.ground.model, perception::GroundModel::kPassThrough);
  EXPECT_FALSE(c.pipeline.lidar.clustering.join_across_rings);
  EXPECT_FLOAT_EQ(c.pipeline.lidar.ground.margin, 0.1f);
  EXPECT_FLOAT_EQ(c.pipeline.lidar.volume.upper_body_highest, 0.0f);
  EXPECT_FLOAT_EQ(c.pipeline.lidar.volume.min_body_separation, 0.4f);
  EXPECT_FALSE(c.pipeline.tracking.stitching.enabled);
  EXPECT_DOUBLE_EQ(c.pipeline.tracking.stitching.max_gap_s, 2.5);
  EXPECT_DOUBLE_EQ(c.pipeline.tracking.duplicates.radius_m, 0.3);
  EXPECT_EQ(c.http.read_timeout_s, 10);  // untouched defaults stay
  const ServerConfig defaults;
  EXPECT_EQ(defaults.pipeline.lidar.volume.frame, perception::VolumeFrame::kClusterAxes);
  EXPECT_EQ(defaults.pipeline.lidar.ground.model, perception::GroundModel::kFittedPlane);
  EXPECT_DOUBLE_EQ(defaults.pipeline.lidar_mount.translation.z(), 0.8);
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
  EXPECT_NE(ErrorOf(R"({"lidar": {"volume_frame": "diagonal"}})").find("lidar.volume_frame"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"lidar": {"upper_body_highest": 0.9}})").find("lidar.upper_body_highest"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"lidar": {"upper_body_radius": 0}})").find("lidar.upper_body_radius"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"lidar": {"min_body_separation": -1}})").find("lidar.min_body_separation"),
            std::string::npos);
  EXPECT_EQ(
      ErrorOf(R"({"http": {"port": 8081}, "lidar": {"ring_widths": [5, 5], "max_width": 1.2}})"),
      "");
}

TEST_F(ServerConfigTest, TheForwardCameraSection) {
  ServerConfig c = DefaultServerConfig();
  EXPECT_TRUE(std::filesystem::exists(c.pipeline.upper_body_template));  // shipped
  ApplyConfigFile(Write(R"({"rgbd": {"fx": 262.5, "fy": 262.5, "cx": 159.5, "cy": 119.5,
                                     "mount_z": 0.6, "find_legs": false,
                                     "upper_body_max_score": 0.3, "template": "t.yaml"}})"),
                  &c);
  EXPECT_DOUBLE_EQ(c.pipeline.rgbd_intrinsics.fx, 262.5);
  EXPECT_DOUBLE_EQ(c.pipeline.rgbd_mount.translation.z(), 0.6);
  EXPECT_FALSE(c.pipeline.rgbd.find_legs);
  EXPECT_DOUBLE_EQ(c.pipeline.rgbd.upper_body.max_score, 0.3);
  EXPECT_EQ(std::filesystem::path(c.pipeline.upper_body_template).filename(), "t.yaml");
  EXPECT_TRUE(std::filesystem::path(c.pipeline.upper_body_template).is_absolute());
  EXPECT_EQ(ErrorOf(R"({"rgbd": {"fx": 0}})"), "config rgbd needs fx, fy > 0 and cx, cy >= 0");
  EXPECT_NE(ErrorOf(R"({"rgbd": {"leg_min_pair_similarity": 1.5}})").find("rgbd"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"rgbd": {"min_head_height_m": 2.5}})").find("min_head_height_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"rgbd": {"colour": true}})").find("colour"), std::string::npos);
}

TEST_F(ServerConfigTest, TrackerAndOnlineLearningSections) {
  ServerConfig c;
  ApplyConfigFile(Write(R"({"tracker": {"filter": "ekf", "std_limit": 1.5, "reorder_window_s": 0.2,
                            "detectors": [
                              {"name": "lidar", "noise_std": [0.08, 0.08], "association": "nnjpda",
                               "seq_size": 2, "seq_time": 0.5},
                              {"name": "legs", "model": "polar", "noise_std": [0.1, 0.04]}]},
                            "online_learning": {"enabled": true, "max_rounds": 5,
                                                "human_min_path": 2.5}})"),
                  &c);
  ValidateConfig(c);
  const auto& t = c.pipeline.tracking.tracker;
  EXPECT_EQ(t.filter, perception::FilterKind::kEkf);
  EXPECT_DOUBLE_EQ(t.std_limit, 1.5);
  EXPECT_DOUBLE_EQ(c.pipeline.tracking.reorder.window_s, 0.2);
  ASSERT_EQ(t.detectors.size(), 2u);
  EXPECT_EQ(t.detectors[0].association, perception::Association::kNnJpda);
  EXPECT_EQ(t.detectors[0].seq_size, 2);
  EXPECT_EQ(t.detectors[1].model, perception::ObservationModel::kPolar);
  EXPECT_DOUBLE_EQ(t.detectors[1].noise_std(1), 0.04);
  EXPECT_TRUE(c.pipeline.learning.enabled);
  EXPECT_EQ(c.pipeline.learning.max_rounds, 5);
  EXPECT_DOUBLE_EQ(c.pipeline.learning.labels.human_min_path, 2.5);
  // The defaults name the FLOBOT detectors.
  std::vector<std::string> names;
  for (const auto& d : ServerConfig{}.pipeline.tracking.tracker.detectors) names.push_back(d.name);
  EXPECT_EQ(names, (std::vector<std::string>{"lidar", "legs", "upper_body", "rgbd_legs"}));

  EXPECT_NE(ErrorOf(R"({"tracker": {"duplicate_share": 1.5}})").find("duplicate_share"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"tracker": {"filter": "kalman"}})"),
            "config tracker.filter must be one of ekf, pf, ukf");
  EXPECT_EQ(ErrorOf(R"({"tracker": {"detectors": [{"name": "a", "colour": 1}]}})"),
            "config: unknown key tracker.detectors[0].colour");
  EXPECT_EQ(ErrorOf(R"({"tracker": {"detectors": [{"noise_std": [1, 1]}]}})"),
            "config tracker.detectors[0].name is required");
  EXPECT_EQ(
      ErrorOf(R"({"tracker": {"detectors": [{"name": "a", "noise_std": [1]}]}})"),
      "config tracker.detectors[0].noise_std must be two numbers (m, m; or m, rad for polar)");
  EXPECT_NE(ErrorOf(R"({"tracker": {"gate_probability": 2}})").find("gate_probability"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"online_learning": {"holdout_every": 1}})").find("holdout_every"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"online_learning": {"human_min_speed": 3}})").find("human_min_speed"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"static_map": {"z_min_m": 2}})").find("z_min_m < z_max_m"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"static_map": {"every_nth_frame": 5, "resolution_m": 0.2}})"), "");
  EXPECT_EQ(ErrorOf(R"({"static_map": {"subtract_structure": false}})"), "");
  EXPECT_NE(ErrorOf(R"({"static_map": {"structure_margin_m": 2}})").find("structure_margin_m in"),
            std::string::npos);
}

}  // namespace
}  // namespace cleanmap::server
