// The FLOBOT 3D-lidar human detector: ground removal (the reference's z pass-through, or the
// floor by what it is), ring clustering, the human-size volume filter, cluster features and the
// SVM. Pure computation on one cloud in the sensor frame.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "perception/lidar/cluster_features.h"
#include "perception/lidar/ground_removal.h"
#include "perception/lidar/lidar_types.h"
#include "perception/lidar/ring_clustering.h"
#include "perception/lidar/svm_classifier.h"

namespace cleanmap::perception {

// Where a cluster's horizontal size is measured.
enum class VolumeFrame {
  // The reference: the box's x and y extents in the sensor frame must both reach min_width. A
  // person seen straight along an axis shows only their depth (0.15-0.2 m) along it and fails.
  kSensorAxes,
  // Along the cluster's own horizontal principal axes, so a person's size does not depend on the
  // bearing they stand at: the major extent within [min_width, max_width], and the minor one at
  // least min_thickness, which a body's visible surface always has and a flat piece of wall (a
  // few centimetres of range noise) does not.
  kClusterAxes,
};

struct VolumeFilterConfig {
  bool enabled = true;
  // Bearing-invariant by default; kSensorAxes is the reference (the shipped model's training).
  VolumeFrame frame = VolumeFrame::kClusterAxes;
  float min_width = 0.2f, max_width = 1.0f;  // horizontal extents, metres (see VolumeFrame)
  float min_thickness = 0.05f;               // kClusterAxes only
  float min_height = 0.5f, max_height = 2.0f;
  // A cluster too wide for a person is often one glued to a shelf, a wall or another person by
  // the ring's tolerance, which grows with range (0.5 m at 12 m) for the sparse vertical beams.
  // Seen from above, the pieces are apart: such a cluster is split again by its points' ground
  // projection with this tolerance, and each piece is filtered on its own (0: never split).
  // Only clusters up to max_split_width across (a person with a trolley, a group, a shelf end):
  // the ring's tolerance also bridges the shadows people cast on walls and racks, and split
  // again those would come apart into person-sized pieces of wall.
  float split_tolerance = 0.1f;
  float max_split_width = 3.0f;
  // Someone standing at a long shelf or a wall is glued to all of it. Wider clusters are split
  // too, but of their pieces only those that stand in front of the rest count: nearer the
  // sensor, by at least this much, than the line between the cluster's points just beside
  // them in bearing (the shelf face on either side of their shadow). A piece of wall cut out
  // between the shadows of people in front of it is on that line (0: never split them).
  float min_standoff = 0.15f;
  // Someone pushing a trolley, pulling a suitcase or leaning on a counter touches it, so no gap
  // parts them from above; their shoulders and head rise over it. A piece still too wide after
  // the split is searched for upper bodies: its points at least upper_body_height above the
  // floor, clustered from above with split_tolerance, each group at most max_width / 2 across.
  // Every point of the piece within upper_body_radius (horizontally) of such a group's centre
  // goes to the nearest one, and each person so cut out is filtered on its own (0: never).
  float upper_body_height = 1.1f;
  float upper_body_radius = 0.35f;
  // Two people side by side touch at the shoulders, but their heads stand apart: a group too
  // wide for one person is looked at again 0.15 m higher, and higher, up to this height, and
  // split if two or more heads (groups with some height to them) come apart (0: never).
  float upper_body_highest = 1.7f;
  // Two people side by side where only one head rises above the rest (the other is shorter, or
  // close enough that the highest beam passes over them) show two bodies but one head. In a
  // cluster up to max_split_width across (wider ones are structure, whose stretches between
  // shadows would be cut too), a group too wide for one person that looking higher does not
  // part is cut in two along its widest axis where that leaves the two halves tightest, if
  // their centres are at least this far apart and each half is narrow enough for one person
  // (0: never).
  float min_body_separation = 0.3f;
};

// What a candidate shows of a person that stays the same from one encounter to the next, for
// knowing them again minutes later (tracking/reidentification.h): how tall they are and how
// their clothes reflect the laser (the VLP-16 reports calibrated reflectivity, 0-100 for diffuse
// surfaces). NaN where the cluster cannot tell.
struct AppearanceConfig {
  float legs_from = 0.2f, legs_to = 0.7f;     // heights above the floor, metres
  float torso_from = 0.95f, torso_to = 1.3f;  // (above a trolley's or a counter's top)
  int min_band_points = 5;                    // returns in a band for its median to count
  // The highest beam's elevation: a body whose top is within top_margin of where that beam
  // passes at its range was cut off, and its height is not known.
  float max_elevation_deg = 15.0f;
  float top_margin = 0.1f;
};

struct Appearance {
  float height = std::numeric_limits<float>::quiet_NaN();             // top above the floor, metres
  float legs_reflectivity = std::numeric_limits<float>::quiet_NaN();  // median of the band
  float torso_reflectivity = std::numeric_limits<float>::quiet_NaN();  // median of the band
};

struct HumanDetectorConfig {
  GroundConfig ground;  // kPassThrough: clustering.z_min and z_max as the reference
  RingClusteringConfig clustering;
  VolumeFilterConfig volume;
  FeatureLayout layout = FeatureLayout::kFlobot71;
  std::string model_path = "data/models/flobot/pedestrian.model";
  std::string range_path = "data/models/flobot/pedestrian.range";
  double threshold = 0.7;  // a candidate is a person when P(person) >= threshold
  AppearanceConfig appearance;
};

struct HumanCandidate {
  ClusterIndices points;
  Box3 box;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  std::vector<double> features;
  double probability = 0.0;
  bool is_person = false;
  Appearance appearance;
};

// The appearance of `cluster` above `floor`, from a lidar `sensor_height` above it.
Appearance AppearanceOf(const LidarCloud& cloud, const ClusterIndices& cluster,
                        const FloorPlane& floor, float sensor_height,
                        const AppearanceConfig& config);

bool PassesVolumeFilter(const LidarCloud& cloud, const ClusterIndices& cluster, const Box3& box,
                        const VolumeFilterConfig& config);

// The clusters of a cloud from a lidar `sensor_height` above the floor that pass the volume
// filter: ground removal, ring clustering and the filter, before any classifier.
std::vector<ClusterIndices> VolumeFilteredClusters(const LidarCloud& cloud, float sensor_height,
                                                   const HumanDetectorConfig& config);

class HumanDetector {
 public:
  // Loads the model; throws InvalidInput (unreadable files, feature count not the layout's).
  explicit HumanDetector(const HumanDetectorConfig& config);
  // With a classifier loaded elsewhere (e.g. a model trained online); config's paths unused.
  HumanDetector(const HumanDetectorConfig& config, std::shared_ptr<const SvmClassifier> classifier);

  // Every cluster that passed the volume filter, classified; the lidar `sensor_height` above the
  // floor (config.ground.sensor_height when not given).
  std::vector<HumanCandidate> Candidates(const LidarCloud& cloud) const;
  std::vector<HumanCandidate> Candidates(const LidarCloud& cloud, float sensor_height) const;
  // Only the people.
  std::vector<HumanCandidate> Detect(const LidarCloud& cloud) const;
  std::vector<HumanCandidate> Detect(const LidarCloud& cloud, float sensor_height) const;

  const HumanDetectorConfig& config() const { return config_; }
  const SvmClassifier& classifier() const { return *classifier_; }

 private:
  HumanDetectorConfig config_;
  std::shared_ptr<const SvmClassifier> classifier_;
};

}  // namespace cleanmap::perception
