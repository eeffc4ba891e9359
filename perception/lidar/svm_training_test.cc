#include "perception/lidar/svm_training.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "common/errors.h"
#include "perception/lidar/human_detector.h"
#include "perception/lidar/svm_classifier.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/vlp16_scene.h"

namespace cleanmap::perception {
namespace {

// Candidates (clusters that pass the volume filter) of generated scenes with people and
// person-sized boxes (bins, parcels, pillars), labelled by which object they came from.
LabelledFeatures GeneratedCandidates(unsigned first_seed, int scenes) {
  LabelledFeatures data;
  for (int s = 0; s < scenes; ++s) {
    std::mt19937 rng(first_seed + static_cast<unsigned>(s));
    std::uniform_real_distribution<float> range(2.5f, 12.0f), bearing(-3.14f, 3.14f),
        unit(0.0f, 1.0f);
    testing::SceneConfig scene;
    scene.seed = first_seed + static_cast<unsigned>(s);
    const float floor_z = -scene.sensor_height;
    for (int k = 0; k < 8; ++k) {
      const float r = range(rng), a = bearing(rng) + 0.785f * static_cast<float>(k);
      const float x = r * std::cos(a), y = r * std::sin(a);
      if (k % 2 == 0) {
        scene.people.push_back({x, y, 0.2f + 0.1f * unit(rng), 1.5f + 0.4f * unit(rng)});
      } else {
        const float w = 0.3f + 0.5f * unit(rng), dd = 0.3f + 0.5f * unit(rng);
        scene.boxes.push_back(
            {Eigen::Vector3f(x - w / 2, y - dd / 2, floor_z),
             Eigen::Vector3f(x + w / 2, y + dd / 2, floor_z + 0.6f + 1.0f * unit(rng)),
             40.0f + 110.0f * unit(rng)});
      }
    }
    const LidarCloud cloud = testing::RenderVlp16(scene);
    for (const auto& c : VolumeFilteredClusters(cloud, scene.sensor_height, {})) {
      const Eigen::Vector3f centre = Centroid(cloud, c);
      bool person = false;
      for (const auto& p : scene.people) {
        person = person || std::hypot(centre.x() - p.x, centre.y() - p.y) < 0.4f;
      }
      data.features.push_back(ComputeClusterFeatures(cloud, c, FeatureLayout::kFlobot71));
      data.labels.push_back(person ? 1 : -1);
    }
  }
  return data;
}

TEST(SvmTrainingTest, TrainsOnGeneratedClustersAndGeneralises) {
  testing::TempDir dir("svm_training");
  const LabelledFeatures train = GeneratedCandidates(100, 25);
  const LabelledFeatures test = GeneratedCandidates(900, 10);
  ASSERT_GT(train.features.size(), 100u);
  SvmTrainingConfig config;
  config.log2_c = {1, 5};
  config.log2_gamma = {-5, -3};
  const SvmTrainingResult result =
      TrainSvm(train, config, dir.File("m.model"), dir.File("m.range"));
  EXPECT_GT(result.cross_validation_accuracy, 0.85);
  EXPECT_GT(result.positives, 20);

  // The written model and range file load like the shipped ones and classify held-out scenes.
  const SvmClassifier classifier(dir.File("m.model"), dir.File("m.range"), 71);
  int tp = 0, fp = 0, fn = 0;
  for (size_t k = 0; k < test.features.size(); ++k) {
    const bool predicted = classifier.PersonProbability(test.features[k]) >= 0.5;
    const bool actual = test.labels[k] == 1;
    tp += predicted && actual;
    fp += predicted && !actual;
    fn += !predicted && actual;
  }
  const double f1 = 2.0 * tp / (2.0 * tp + fp + fn);
  EXPECT_GT(f1, 0.85) << "tp " << tp << " fp " << fp << " fn " << fn;
}

TEST(SvmTrainingTest, ReadsLibsvmFilesAndRefusesOneClass) {
  testing::TempDir dir("svm_training");
  std::ofstream(dir.File("f.txt")) << "1 1:0.5 3:2\n-1 2:1\n\n+1 1:1 2:1 3:1\n";
  const LabelledFeatures data = ReadLibsvmFile(dir.File("f.txt"), 3);
  ASSERT_EQ(data.features.size(), 3u);
  EXPECT_EQ(data.labels, (std::vector<int>{1, -1, 1}));
  EXPECT_EQ(data.features[0], (std::vector<double>{0.5, 0.0, 2.0}));
  std::ofstream(dir.File("bad.txt")) << "1 4:1\n";
  EXPECT_THROW(ReadLibsvmFile(dir.File("bad.txt"), 3), InvalidInput);
  LabelledFeatures one_class{{{1.0}, {2.0}, {3.0}, {4.0}, {5.0}}, {1, 1, 1, 1, 1}};
  EXPECT_THROW(TrainSvm(one_class, {}, dir.File("x.model"), dir.File("x.range")), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception
