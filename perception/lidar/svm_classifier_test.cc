#include "perception/lidar/svm_classifier.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <numeric>

#include "common/errors.h"
#include "perception/lidar/cloud_io.h"
#include "perception/lidar/cluster_features.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::perception {
namespace {

const std::string kFlobot = "data/models/flobot/";
const std::string kOnline = "../shared/data/svm_pedestrian/online_learning/";

TEST(SvmClassifierTest, BothPublishedModelsLoadAndPredict) {
  LidarCloud cloud = ReadCloudFile("../shared/data/pointclouds/kitti/000000_Pedestrian_0.bin");
  for (auto& p : cloud) {
    p.x += 8.73f;
    p.y -= 1.856f;
    p.z -= 1.6f;
    p.intensity *= 255.0f;  // KITTI reflectance 0-1 onto the VLP-16's 0-255 scale
  }
  ClusterIndices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  const SvmClassifier flobot(kFlobot + "pedestrian.model", kFlobot + "pedestrian.range", 71);
  EXPECT_EQ(flobot.feature_count(), 71);
  const double p71 =
      flobot.PersonProbability(ComputeClusterFeatures(cloud, all, FeatureLayout::kFlobot71));
  const SvmClassifier online(kOnline + "pedestrian.model", kOnline + "pedestrian.range", 61);
  const double p61 =
      online.PersonProbability(ComputeClusterFeatures(cloud, all, FeatureLayout::kOnline61));
  for (double p : {p71, p61}) {
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
  }
  // A cube of points is no person for either model.
  LidarCloud cube;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j)
      cube.push_back({5.0f + 0.1f * float(i), 0.1f * float(j), -0.5f, 40.0f});
  }
  ClusterIndices cube_all(cube.size());
  std::iota(cube_all.begin(), cube_all.end(), 0);
  EXPECT_LT(
      flobot.PersonProbability(ComputeClusterFeatures(cube, cube_all, FeatureLayout::kFlobot71)),
      0.7);
}

// The shipped model's support vectors, unscaled: as many of each class as its header says, and
// scaled back they are the model's own vectors (so their decision values put most of them on
// their side of the boundary).
TEST(SvmClassifierTest, SupportVectorsComeBackInRawFeatures) {
  const SvmClassifier flobot(kFlobot + "pedestrian.model", kFlobot + "pedestrian.range", 71);
  const auto svs = flobot.SupportVectors();
  ASSERT_EQ(svs.size(), 554u);  // total_sv
  int people = 0, agree = 0;
  for (const auto& sv : svs) {
    ASSERT_EQ(sv.features.size(), 71u);
    people += sv.label == 1;
    for (double v : flobot.Scale(sv.features)) {
      EXPECT_GE(v, -1.0 - 1e-9);
      EXPECT_LE(v, 1.0 + 1e-9);
    }
    agree += (flobot.PersonProbability(sv.features) >= 0.5) == (sv.label == 1);
  }
  EXPECT_EQ(people, 299);  // nr_sv 299 255, label 1 first
  // Support vectors lie on or inside the margin, some on the wrong side: most still agree.
  EXPECT_GT(agree, 0.7 * 554);
  std::cout << agree << " of 554 support vectors on their side\n";
}

TEST(SvmClassifierTest, ScalingFollowsSvmScale) {
  testing::TempDir dir("svm_test");
  // A 71-feature range file, written out of order, with feature 3 single-valued.
  std::ofstream range(dir.File("r.range"));
  range << "x\n-1 1\n";
  for (int k = 71; k >= 1; --k)
    range << k << " " << (k == 3 ? 5 : 0) << " " << (k == 3 ? 5 : 10) << "\n";
  range.close();
  const SvmClassifier c(kFlobot + "pedestrian.model", dir.File("r.range"), 71);
  std::vector<double> features(71, 5.0);
  features[0] = 0.0;   // = min -> lower
  features[1] = 10.0;  // = max -> upper
  features[3] = 12.5;  // beyond max: not clipped
  const auto scaled = c.Scale(features);
  EXPECT_EQ(scaled[0], -1.0);
  EXPECT_EQ(scaled[1], 1.0);
  EXPECT_EQ(scaled[2], 5.0);  // single-valued: left unscaled
  EXPECT_DOUBLE_EQ(scaled[3], 1.5);
  EXPECT_DOUBLE_EQ(scaled[4], 0.0);
  EXPECT_THROW(c.Scale(std::vector<double>(61, 0.0)), InvalidInput);
}

TEST(SvmClassifierTest, RefusesMismatchedOrBrokenFiles) {
  // The 61-feature model with the 71-feature layout: a clear error, not silent nonsense.
  try {
    SvmClassifier(kOnline + "pedestrian.model", kOnline + "pedestrian.range", 71);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("61 features, but the chosen feature layout has 71"),
              std::string::npos)
        << e.what();
  }
  testing::TempDir dir("svm_test");
  std::ofstream(dir.File("bad.model")) << "svm_type nonsense\n";
  EXPECT_THROW(SvmClassifier(dir.File("bad.model"), kFlobot + "pedestrian.range", 71),
               InvalidInput);
  EXPECT_THROW(SvmClassifier(dir.File("none.model"), kFlobot + "pedestrian.range", 71),
               InvalidInput);
  std::ofstream(dir.File("bad.range")) << "y\n";
  EXPECT_THROW(SvmClassifier(kFlobot + "pedestrian.model", dir.File("bad.range"), 71),
               InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception
