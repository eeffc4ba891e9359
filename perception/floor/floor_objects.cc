#include "perception/floor/floor_objects.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace cleanmap::perception {

namespace {

// Every pixel's height over the fitted floor, sorted into floor (within the noise band),
// protruding (above it) and excluded (no depth, or ignored).
struct HeightClasses {
  cv::Mat protruding, height;  // CV_8U 0/255, CV_32F metres
  int floor_pixels = 0;
  int u_min = 0, u_max = -1, v_min = 0,
      v_max = -1;  // where protruding pixels are (u_max < 0: none)
};

// Height(z r) = z (n.r) - d - q(z s.r, z t.r), with r = ((u - cx)/fx, (v - cy)/fy, 1): the dot
// products are affine in u for a row, so each pixel costs a few multiplications.
HeightClasses ClassifyHeights(const DepthImage& depth, const CameraIntrinsics& k,
                              const FloorModel& floor, const MaskImage& ignore,
                              const DepthNoiseModel& noise, const FloorObjectConfig& c,
                              FloorSegmentation* out) {
  const int w = depth.width, h = depth.height;
  HeightClasses hc;
  hc.protruding = cv::Mat(h, w, CV_8U, cv::Scalar(0));
  hc.height = cv::Mat(h, w, CV_32F, cv::Scalar(0));
  hc.u_min = w;
  hc.v_min = h;
  const auto& q = floor.quadratic;
  for (int v = 0; v < h; ++v) {
    const double ry = (v - k.cy) / k.fy;
    const double n_row = floor.normal.y() * ry + floor.normal.z();
    const double s_row = floor.axis_s.y() * ry + floor.axis_s.z();
    const double t_row = floor.axis_t.y() * ry + floor.axis_t.z();
    const uint16_t* d = depth.Row(v);
    uint8_t* up = hc.protruding.ptr<uint8_t>(v);
    float* hp = hc.height.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      if (d[u] == 0 || (!ignore.empty() && ignore.At(u, v) != 0)) {
        out->excluded.At(u, v) = 255;
        continue;
      }
      const double z = d[u] / 1000.0;
      const double rx = (u - k.cx) / k.fx;
      const double ps = z * (floor.axis_s.x() * rx + s_row),
                   pt = z * (floor.axis_t.x() * rx + t_row);
      const double height =
          z * (floor.normal.x() * rx + n_row) - floor.offset -
          (q(0) + q(1) * ps + q(2) * pt + q(3) * ps * ps + q(4) * ps * pt + q(5) * pt * pt);
      const double band = c.min_sigmas * noise.Sigma(z);
      hp[u] = static_cast<float>(height);
      if (std::abs(height) <= band) {
        out->floor.At(u, v) = 255;
        ++hc.floor_pixels;
      } else if (height > std::max(band, c.min_height_m)) {
        up[u] = 255;
        hc.u_min = std::min(hc.u_min, u), hc.u_max = std::max(hc.u_max, u);
        hc.v_min = std::min(hc.v_min, v), hc.v_max = std::max(hc.v_max, v);
      }
    }
  }
  return hc;
}

struct ObjectAccumulator {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double s0 = 1e300, s1 = -1e300, t0 = 1e300, t1 = -1e300, top = 0;
  int pixels = 0;
};

// The kept components' pixels in `objects` (ROI coordinates), and each one's footprint on the
// floor: its pixels moved down along the normal.
std::vector<ObjectAccumulator> AccumulateObjects(const cv::Mat& labels,
                                                 const std::vector<int>& keep, const cv::Rect& roi,
                                                 const DepthImage& depth, const CameraIntrinsics& k,
                                                 const FloorModel& floor, const cv::Mat& height_map,
                                                 cv::Mat& objects) {
  std::vector<ObjectAccumulator> acc(keep.size());
  for (int y = 0; y < roi.height; ++y) {
    const int* lp = labels.ptr<int>(y);
    for (int x = 0; x < roi.width; ++x) {
      const int l = lp[x];
      if (l == 0 || !keep[static_cast<size_t>(l)]) continue;
      const int u = roi.x + x, v = roi.y + y;
      objects.at<uint8_t>(y, x) = 255;
      const Eigen::Vector3d p = BackProject(k, u, v, depth.At(u, v) / 1000.0);
      const double height = height_map.at<float>(v, u);
      const Eigen::Vector3d foot = p - height * floor.normal;
      ObjectAccumulator& a = acc[static_cast<size_t>(l)];
      a.sum += foot;
      const double s = floor.axis_s.dot(foot), t = floor.axis_t.dot(foot);
      a.s0 = std::min(a.s0, s), a.s1 = std::max(a.s1, s);
      a.t0 = std::min(a.t0, t), a.t1 = std::max(a.t1, t);
      a.top = std::max(a.top, height);
      ++a.pixels;
    }
  }
  return acc;
}

// Objects grow by the exclusion margin and leave the floor mask; returns the floor pixels left.
int ExcludeObjects(cv::Mat& objects, const cv::Rect& roi, const FloorObjectConfig& c,
                   int floor_pixels, FloorSegmentation* out) {
  if (c.exclusion_margin_px > 0 && !out->objects.empty()) {
    const int size = 2 * c.exclusion_margin_px + 1;
    cv::dilate(objects, objects,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size)));
  }
  for (int y = 0; y < roi.height; ++y) {
    const uint8_t* op = objects.ptr<uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (op[x] == 0) continue;
      const int u = roi.x + x, v = roi.y + y;
      out->excluded.At(u, v) = 255;
      if (out->floor.At(u, v) != 0) {
        out->floor.At(u, v) = 0;
        --floor_pixels;
      }
    }
  }
  return floor_pixels;
}

}  // namespace

FloorSegmentation SegmentFloor(const DepthImage& depth, const CameraIntrinsics& k,
                               const FloorModel& floor, const MaskImage& ignore,
                               const DepthNoiseModel& noise, const FloorObjectConfig& c) {
  const int w = depth.width, h = depth.height;
  const double image_pixels = static_cast<double>(w) * h;
  FloorSegmentation out;
  out.floor = MaskImage(w, h);
  out.excluded = MaskImage(w, h);
  HeightClasses hc = ClassifyHeights(depth, k, floor, ignore, noise, c, &out);
  out.floor_fraction = hc.floor_pixels / image_pixels;
  if (hc.u_max < 0) return out;
  // Grouping runs on the region around the protruding pixels only (objects are small in view),
  // widened so that the exclusion margin fits.
  const int pad = c.exclusion_margin_px + 2;
  const cv::Rect roi = cv::Rect(hc.u_min - pad, hc.v_min - pad, hc.u_max - hc.u_min + 1 + 2 * pad,
                                hc.v_max - hc.v_min + 1 + 2 * pad) &
                       cv::Rect(0, 0, w, h);
  // An opening removes isolated noisy pixels before grouping.
  cv::Mat opened;
  cv::morphologyEx(hc.protruding(roi), opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8, CV_32S);
  std::vector<int> keep(static_cast<size_t>(n), 0);
  for (int l = 1; l < n; ++l) {
    keep[static_cast<size_t>(l)] = stats.at<int>(l, cv::CC_STAT_AREA) >= c.min_pixels;
  }
  cv::Mat objects(roi.size(), CV_8U, cv::Scalar(0));
  const auto acc = AccumulateObjects(labels, keep, roi, depth, k, floor, hc.height, objects);
  for (int l = 1; l < n; ++l) {
    const ObjectAccumulator& a = acc[static_cast<size_t>(l)];
    if (!keep[static_cast<size_t>(l)] || a.pixels == 0) continue;
    FloorObject o;
    o.centroid = a.sum / a.pixels;
    o.width_m = a.s1 - a.s0;
    o.length_m = a.t1 - a.t0;
    o.height_m = a.top;
    o.pixels = a.pixels;
    o.u0 = roi.x + stats.at<int>(l, cv::CC_STAT_LEFT);
    o.v0 = roi.y + stats.at<int>(l, cv::CC_STAT_TOP);
    o.u1 = o.u0 + stats.at<int>(l, cv::CC_STAT_WIDTH) - 1;
    o.v1 = o.v0 + stats.at<int>(l, cv::CC_STAT_HEIGHT) - 1;
    out.objects.push_back(o);
  }
  out.floor_fraction = ExcludeObjects(objects, roi, c, hc.floor_pixels, &out) / image_pixels;
  return out;
}

}  // namespace cleanmap::perception
