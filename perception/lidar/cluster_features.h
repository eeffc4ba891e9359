// The feature vector of a cluster, in the layouts the published FLOBOT models were trained on.
//
// kFlobot71 (LCAS/FLOBOT's shipped pedestrian.model), for a cluster of N points, sensor frame:
//   1      N
//   2      min over points of x^2 + y^2 + z^2 (squared: the reference takes no square root)
//   3-8    covariance / N (xx xy xz yy yz zz) of the points after pcl::PCA::project, taken about
//          the sensor-frame centroid (the reference's quirk, kept so the model sees its numbers)
//   9-14   inertia tensor of the same projected points (sum, not divided by N)
//   15-34  10 equal-height slices between min and max z: x-extent, y-extent interleaved
//   35-44  squared norm of each slice's centroid (empty slice: 0; zero-height cluster: all 0)
//   45-69  25-bin histogram of intensities between the cluster's min and max
//   70, 71 population standard deviation and mean of the intensity
// kOnline61 (yzrobot/online_learning, IROS'17): the same without the slice centroid norms.
// When all intensities are equal the reference's bin width is 0/0; std::min(24, NaN) then puts
// every point in bin 25, and so does cleanmap, so that such clusters look as the model expects.
#pragma once

#include <string>
#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::perception {

enum class FeatureLayout { kFlobot71, kOnline61 };

int FeatureCount(FeatureLayout layout);
std::string ToString(FeatureLayout layout);

std::vector<double> ComputeClusterFeatures(const LidarCloud& cloud, const ClusterIndices& cluster,
                                           FeatureLayout layout);

}  // namespace cleanmap::perception
