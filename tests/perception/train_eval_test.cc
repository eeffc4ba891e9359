// train-svm and eval-detector end to end through the command line, on generated VLP-16 scenes:
// person and non-person clusters written as .bin files train a model; the model then scores
// held-out scenes labelled in the L-CAS format.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "perception/lidar/human_detector.h"
#include "server/cli.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/vlp16_scene.h"

namespace cleanmap {
namespace {

using perception::LidarCloud;

void WriteBin(const std::string& path, const LidarCloud& cloud,
              const perception::ClusterIndices& indices) {
  std::ofstream out(path, std::ios::binary);
  for (int k : indices) out.write(reinterpret_cast<const char*>(&cloud[k]), sizeof(float) * 4);
}

testing::SceneConfig RandomScene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> range(2.5f, 12.0f), jitter(-0.3f, 0.3f), unit(0, 1);
  testing::SceneConfig scene;
  scene.seed = seed;
  const float floor_z = -scene.sensor_height;
  for (int k = 0; k < 8; ++k) {
    const float r = range(rng), a = 0.785f * static_cast<float>(k) + jitter(rng);
    const float x = r * std::cos(a), y = r * std::sin(a);
    if (k % 2 == 0) {
      scene.people.push_back({x, y, 0.2f + 0.1f * unit(rng), 1.5f + 0.4f * unit(rng)});
    } else {
      const float w = 0.3f + 0.5f * unit(rng), d = 0.3f + 0.5f * unit(rng);
      scene.boxes.push_back({Eigen::Vector3f(x - w / 2, y - d / 2, floor_z),
                             Eigen::Vector3f(x + w / 2, y + d / 2, floor_z + 0.6f + unit(rng)),
                             40.0f + 110.0f * unit(rng)});
    }
  }
  return scene;
}

int Cli(const std::vector<std::string>& args, std::string* out) {
  std::ostringstream o, e;
  const int rc = server::RunCli(args, o, e);
  *out = o.str();
  EXPECT_EQ(rc, 0) << e.str();
  return rc;
}

TEST(TrainEvalTest, TrainedModelScoresHeldOutScenesWellAboveChance) {
  testing::TempDir dir("train_eval");
  std::filesystem::create_directories(dir.path() / "pos");
  std::filesystem::create_directories(dir.path() / "neg");
  std::filesystem::create_directories(dir.path() / "clouds");
  std::filesystem::create_directories(dir.path() / "labels");
  int written = 0;
  for (unsigned s = 0; s < 40; ++s) {
    const testing::SceneConfig scene = RandomScene(500 + s);
    const LidarCloud cloud = testing::RenderVlp16(scene);
    if (s < 30) {  // training clusters
      for (const auto& c : perception::VolumeFilteredClusters(cloud, scene.sensor_height, {})) {
        const Eigen::Vector3f m = perception::Centroid(cloud, c);
        bool person = false;
        for (const auto& p : scene.people) person |= std::hypot(m.x() - p.x, m.y() - p.y) < 0.4f;
        WriteBin(
            (dir.path() / (person ? "pos" : "neg") / (std::to_string(written++) + ".bin")).string(),
            cloud, c);
      }
      continue;
    }
    // Held-out frame and its L-CAS labels: each person's box around the points that hit them.
    const std::string stem = "frame" + std::to_string(s);
    perception::ClusterIndices all(cloud.size());
    std::iota(all.begin(), all.end(), 0);
    WriteBin((dir.path() / "clouds" / (stem + ".bin")).string(), cloud, all);
    std::ofstream labels(dir.path() / "labels" / (stem + ".txt"));
    for (const auto& p : scene.people) {
      perception::ClusterIndices hit;
      for (size_t k = 0; k < cloud.size(); ++k) {
        if (std::hypot(cloud[k].x - p.x, cloud[k].y - p.y) < p.radius + 0.05f &&
            cloud[k].z > -scene.sensor_height + 0.02f) {
          hit.push_back(static_cast<int>(k));
        }
      }
      if (hit.size() < 5) continue;
      const auto box = perception::BoundingBox(cloud, hit);
      const auto c = perception::Centroid(cloud, hit);
      labels << "pedestrian " << c.x() << " " << c.y() << " " << c.z() << " " << box.min.x() << " "
             << box.min.y() << " " << box.min.z() << " " << box.max.x() << " " << box.max.y() << " "
             << box.max.z() << " 0\n";
    }
  }
  std::string out;
  ASSERT_EQ(Cli({"train-svm", "--positives", dir.File("pos"), "--negatives", dir.File("neg"),
                 "--out-model", dir.File("m.model"), "--out-range", dir.File("m.range")},
                &out),
            0);
  const auto trained = nlohmann::json::parse(out);
  EXPECT_GT(trained["samples"].get<int>(), 100);
  EXPECT_GT(trained["cross_validation_accuracy"].get<double>(), 0.85);

  ASSERT_EQ(
      Cli({"eval-detector", "--clouds", dir.File("clouds"), "--labels", dir.File("labels"),
           "--model", dir.File("m.model"), "--range", dir.File("m.range"), "--threshold", "0.5"},
          &out),
      0);
  std::cout << "eval-detector: " << out;  // the figures, for the log
  const auto score = nlohmann::json::parse(out);
  EXPECT_EQ(score["frames"], 10);
  EXPECT_GT(score["true_positives"].get<int>(), 20);
  EXPECT_GT(score["f1"].get<double>(), 0.7) << out;
  EXPECT_GT(score["accuracy"].get<double>(), 0.7) << out;
}

}  // namespace
}  // namespace cleanmap
