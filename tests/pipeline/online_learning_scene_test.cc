// Online learning end to end on generated VLP-16 frames: the server's lidar detector (the real
// clustering, features and libsvm) starts from a weak model trained on six clusters; people walk
// and objects stand in the scene; the learner labels clusters by their trajectories alone, and
// each round's model goes through the map store (versioned, activated only if not worse). The
// active model's F1 on separately generated, ground-truth-labelled frames must rise.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "mapstore/map_store.h"
#include "perception/lidar/human_detector.h"
#include "pipeline/lidar_models.h"
#include "pipeline/online_learning.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/vlp16_scene.h"

namespace cleanmap {
namespace {

using perception::HumanCandidate;

// People walk radially back and forth between 3 m and 10 m along bearings away from the sensor
// axes (where the volume filter sees too little depth); boxes stand on other bearings.
struct Scene {
  std::vector<float> walker_bearings = {0.35f, 1.15f, 2.0f, 2.75f, 3.6f, 4.4f};
  std::vector<float> walker_speeds = {0.6f, 0.75f, 0.9f, 0.65f, 0.8f, 0.7f};
  struct Box {
    float bearing, range, width, depth, height;
  };
  std::vector<Box> boxes = {{0.75f, 6.0f, 0.5f, 0.4f, 1.0f},  {1.6f, 4.5f, 0.6f, 0.6f, 0.8f},
                            {2.4f, 8.0f, 0.4f, 0.5f, 1.4f},   {3.2f, 5.5f, 0.7f, 0.4f, 1.2f},
                            {4.0f, 7.0f, 0.45f, 0.45f, 1.6f}, {5.2f, 3.8f, 0.5f, 0.7f, 0.9f}};

  testing::SceneConfig At(double t, unsigned seed) const {
    testing::SceneConfig c;
    c.seed = seed;
    const float floor_z = -c.sensor_height;
    for (size_t k = 0; k < walker_bearings.size(); ++k) {
      const double along = std::fmod(walker_speeds[k] * t + 1.7 * static_cast<double>(k), 14.0);
      const float r = static_cast<float>(3.0 + (along < 7 ? along : 14 - along));
      c.people.push_back(
          {r * std::cos(walker_bearings[k]), r * std::sin(walker_bearings[k]), 0.25f, 1.75f});
    }
    for (const Box& b : boxes) {
      const float x = b.range * std::cos(b.bearing), y = b.range * std::sin(b.bearing);
      c.boxes.push_back({Eigen::Vector3f(x - b.width / 2, y - b.depth / 2, floor_z),
                         Eigen::Vector3f(x + b.width / 2, y + b.depth / 2, floor_z + b.height),
                         60.0f});
    }
    return c;
  }
};

bool IsPerson(const HumanCandidate& c, const testing::SceneConfig& scene) {
  for (const auto& p : scene.people) {
    if (std::hypot(c.centroid.x() - p.x, c.centroid.y() - p.y) < 0.5f) return true;
  }
  return false;
}

// Frames of other scenes (people and boxes at random places), every candidate labelled.
perception::LabelledFeatures EvaluationSet(const perception::HumanDetector& detector) {
  perception::LabelledFeatures set;
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> range(3.0f, 11.0f), u(0, 1);
  for (int f = 0; f < 12; ++f) {
    testing::SceneConfig scene;
    scene.seed = 900 + f;
    const float floor_z = -scene.sensor_height;
    for (int k = 0; k < 8; ++k) {
      const float r = range(rng);
      // Keep clear of the sensor axes, like the scene above.
      const float a = 0.3f + static_cast<float>(k) * 0.785f + 0.2f * u(rng);
      const float x = r * std::cos(a), y = r * std::sin(a);
      if (k % 2 == 0) {
        scene.people.push_back({x, y, 0.22f + 0.06f * u(rng), 1.6f + 0.25f * u(rng)});
      } else {
        const float w = 0.4f + 0.3f * u(rng), d = 0.4f + 0.3f * u(rng);
        scene.boxes.push_back(
            {Eigen::Vector3f(x - w / 2, y - d / 2, floor_z),
             Eigen::Vector3f(x + w / 2, y + d / 2, floor_z + 0.8f + 0.8f * u(rng)), 60.0f});
      }
    }
    const auto cloud = testing::RenderVlp16(scene);
    for (const auto& c : detector.Candidates(cloud)) {
      set.features.push_back(c.features);
      set.labels.push_back(IsPerson(c, scene) ? 1 : -1);
    }
  }
  return set;
}

TEST(OnlineLearningSceneTest, ActiveModelF1RisesOverRoundsFromAWeakStart) {
  testing::TempDir dir("online_scene");
  const Scene scene;
  // The weak start: a model from one person and one box cluster of each of three frames.
  perception::HumanDetectorConfig config;
  {
    perception::LabelledFeatures tiny;
    for (int f = 0; f < 3; ++f) {
      const auto s = scene.At(20.0 * f, 10 + f);
      const auto cloud = testing::RenderVlp16(s);
      bool have_person = false, have_box = false;
      for (const auto& cluster :
           perception::VolumeFilteredClusters(cloud, s.sensor_height, config)) {
        HumanCandidate c;
        c.centroid = perception::Centroid(cloud, cluster);
        const bool person = IsPerson(c, s);
        if ((person && have_person) || (!person && have_box)) continue;
        (person ? have_person : have_box) = true;
        tiny.features.push_back(perception::ComputeClusterFeatures(cloud, cluster, config.layout));
        tiny.labels.push_back(person ? 1 : -1);
      }
    }
    ASSERT_EQ(tiny.labels.size(), 6u);
    perception::TrainSvm(tiny, {{1}, {-3}, 2}, dir.File("weak.model"), dir.File("weak.range"));
  }
  config.model_path = dir.File("weak.model");
  config.range_path = dir.File("weak.range");

  mapstore::MapStoreConfig store_config;
  store_config.path = dir.File("map.db");
  mapstore::MapStore store(store_config);
  pipeline::LidarModels models(store, config);
  pipeline::OnlineLearningConfig learning;
  learning.enabled = true;
  pipeline::OnlineLearner learner(learning, perception::FeatureCount(config.layout), models);

  // Features depend only on the clustering, not on the model: one evaluation set for all.
  const perception::LabelledFeatures evaluation = EvaluationSet(*models.Detector());
  std::vector<double> f1 = {pipeline::F1(models.Detector()->classifier(), evaluation, 0.7)};
  int64_t version = models.active_version();
  for (int k = 0; k < 5 * 150 && learner.Status().rounds_done < learning.max_rounds; ++k) {
    const double t = 0.2 * k;
    const auto cloud = testing::RenderVlp16(scene.At(t, 1000 + k));
    std::vector<pipeline::LearningCandidate> candidates;
    for (const auto& c : models.Detector()->Candidates(cloud)) {
      candidates.push_back({c.features, c.centroid.x(), c.centroid.y()});  // robot at the origin
    }
    learner.AddFrame("parked", 1.8e9 + t, candidates);
    learner.WaitIdle();
    if (models.active_version() != version) {
      version = models.active_version();
      f1.push_back(pipeline::F1(models.Detector()->classifier(), evaluation, 0.7));
    }
  }
  const auto status = learner.Status();
  std::cout << "evaluation clusters " << evaluation.labels.size() << ", F1 by active model:";
  for (double v : f1) std::cout << " " << v;
  std::cout << "\n";
  ASSERT_EQ(status.rounds_done, learning.max_rounds) << status.last_error;
  // Every round was stored; the ones that scored worse on held-back samples were not activated.
  EXPECT_EQ(store.ListModels(pipeline::kLidarModelKind).size(),
            static_cast<size_t>(learning.max_rounds));
  ASSERT_GE(f1.size(), 2u);
  EXPECT_LT(f1.front(), 0.75);
  EXPECT_GT(f1.back(), f1.front() + 0.15);
  EXPECT_GT(f1.back(), 0.85);
}

}  // namespace
}  // namespace cleanmap
