#include "perception/floor/floor_objects.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <utility>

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
// products are affine in u for a row, so each pixel costs a few multiplications: a row at a time
// in single precision, in a loop without branches that the compiler vectorises. A pixel whose
// height lies within kRecheckM of a threshold is computed again in double precision: the floor's
// edge pixels decide what the dirt detector learns from a frame, and they must not move with the
// rounding.
constexpr double kRecheckM = 1e-5;  // single precision's error is ~1e-7 m at these ranges

struct HeightRows {
  std::vector<float> n_x, s_x, t_x;  // per column: axis.x (u - cx) / fx
  std::vector<float> height, band;   // per pixel of the current row; band: min_sigmas sigma(z)
  HeightRows(int w, const CameraIntrinsics& k, const FloorModel& floor) : height(w), band(w) {
    for (int u = 0; u < w; ++u) {
      const double rx = (u - k.cx) / k.fx;
      n_x.push_back(static_cast<float>(floor.normal.x() * rx));
      s_x.push_back(static_cast<float>(floor.axis_s.x() * rx));
      t_x.push_back(static_cast<float>(floor.axis_t.x() * rx));
    }
  }
};

void RowHeights(const uint16_t* d, int v, const CameraIntrinsics& k, const FloorModel& floor,
                const DepthNoiseModel& noise, double min_sigmas, HeightRows& rows) {
  const double ry = (v - k.cy) / k.fy;
  const auto n_row = static_cast<float>(floor.normal.y() * ry + floor.normal.z());
  const auto s_row = static_cast<float>(floor.axis_s.y() * ry + floor.axis_s.z());
  const auto t_row = static_cast<float>(floor.axis_t.y() * ry + floor.axis_t.z());
  const auto offset = static_cast<float>(floor.offset);
  float q[6];
  for (int i = 0; i < 6; ++i) q[i] = static_cast<float>(floor.quadratic(i));
  const auto a = static_cast<float>(min_sigmas * noise.a),
             b = static_cast<float>(min_sigmas * noise.b), z0 = static_cast<float>(noise.z0);
  const int w = static_cast<int>(rows.n_x.size());
  const float *n_x = rows.n_x.data(), *s_x = rows.s_x.data(), *t_x = rows.t_x.data();
  float *height = rows.height.data(), *band = rows.band.data();
  for (int u = 0; u < w; ++u) {
    const float z = static_cast<float>(d[u]) * 0.001f;
    const float ps = z * (s_x[u] + s_row), pt = z * (t_x[u] + t_row);
    height[u] = z * (n_x[u] + n_row) - offset -
                (q[0] + q[1] * ps + q[2] * pt + q[3] * ps * ps + q[4] * ps * pt + q[5] * pt * pt);
    band[u] = a + b * (z - z0) * (z - z0);
  }
}

// The height and band of one pixel in double precision, for the pixels near a threshold.
void ExactHeight(int u, int v, uint16_t mm, const CameraIntrinsics& k, const FloorModel& floor,
                 const DepthNoiseModel& noise, double min_sigmas, double* height, double* band) {
  const double z = mm / 1000.0;
  *height = floor.Height(BackProject(k, u, v, z));
  *band = min_sigmas * noise.Sigma(z);
}

// One row's classes from the single-precision heights, in a loop without branches that the
// compiler vectorises; `near` marks the pixels close enough to a threshold to be checked again.
// Returns the row's floor and protruding pixel counts.
std::pair<int, int> ClassifyRow(const uint16_t* __restrict d, const uint8_t* __restrict ignored,
                                const float* __restrict heights, const float* __restrict bands,
                                const FloorObjectConfig& c, int w, uint8_t* __restrict excluded,
                                uint8_t* __restrict on_floor, uint8_t* __restrict up,
                                float* __restrict hp, uint8_t* __restrict near) {
  const auto min_height = static_cast<float>(c.min_height_m);
  // A little wider than kRecheckM, so that every pixel the double-precision test picks is here.
  constexpr auto kNear = static_cast<float>(2 * kRecheckM);
  int floor_pixels = 0, protruding_pixels = 0;
  for (int u = 0; u < w; ++u) {
    const float height = heights[u], band = bands[u], magnitude = std::abs(height);
    const int valid = (d[u] != 0) & (ignored[u] == 0);
    const int flat = magnitude <= band;
    const int high = (1 - flat) & (height > band) & (height > min_height);
    excluded[u] = static_cast<uint8_t>(255 * (1 - valid));
    on_floor[u] = static_cast<uint8_t>(255 * (valid & flat));
    up[u] = static_cast<uint8_t>(255 * (valid & high));
    hp[u] = height * static_cast<float>(valid);
    near[u] = static_cast<uint8_t>(
        valid & ((std::abs(magnitude - band) < kNear) | (std::abs(height - min_height) < kNear)));
    floor_pixels += valid & flat, protruding_pixels += valid & high;
  }
  return {floor_pixels, protruding_pixels};
}

// The pixels of a row that `near` marks, classified again where the double-precision test asks
// for it; returns the change in the row's floor and protruding counts. Most 8-pixel words of
// `near` are zero and skipped whole.
std::pair<int, int> RecheckNearThresholds(const uint8_t* near, const uint16_t* d, int v,
                                          const HeightRows& rows, const CameraIntrinsics& k,
                                          const FloorModel& floor, const DepthNoiseModel& noise,
                                          const FloorObjectConfig& c, uint8_t* on_floor,
                                          uint8_t* up, float* hp) {
  const int w = static_cast<int>(rows.height.size());
  int floor_change = 0, protruding_change = 0;
  for (int u0 = 0; u0 < w; u0 += 8) {
    uint64_t word = 0;
    std::memcpy(&word, near + u0, static_cast<size_t>(std::min(8, w - u0)));
    if (word == 0) continue;
    for (int u = u0; u < std::min(u0 + 8, w); ++u) {
      if (near[u] == 0) continue;
      double height = rows.height[u], band = rows.band[u];
      // The row pass's test in double precision: only these pixels can change class.
      if (std::abs(std::abs(height) - band) >= kRecheckM &&
          std::abs(height - c.min_height_m) >= kRecheckM) {
        continue;
      }
      ExactHeight(u, v, d[u], k, floor, noise, c.min_sigmas, &height, &band);
      hp[u] = static_cast<float>(height);
      const bool flat = std::abs(height) <= band;
      const bool high = !flat && height > std::max(band, c.min_height_m);
      floor_change += flat - (on_floor[u] != 0), protruding_change += high - (up[u] != 0);
      on_floor[u] = flat ? 255 : 0;
      up[u] = high ? 255 : 0;
    }
  }
  return {floor_change, protruding_change};
}

HeightClasses ClassifyHeights(const DepthImage& depth, const CameraIntrinsics& k,
                              const FloorModel& floor, const MaskImage& ignore,
                              const DepthNoiseModel& noise, const FloorObjectConfig& c,
                              FloorSegmentation* out) {
  const int w = depth.width, h = depth.height;
  HeightClasses hc;
  hc.protruding = cv::Mat(h, w, CV_8U);
  hc.height = cv::Mat(h, w, CV_32F);
  hc.u_min = w;
  hc.v_min = h;
  HeightRows rows(w, k, floor);
  const std::vector<uint8_t> no_ignore(static_cast<size_t>(w), 0);
  std::vector<uint8_t> near(static_cast<size_t>(w));
  for (int v = 0; v < h; ++v) {
    const uint16_t* d = depth.Row(v);
    uint8_t* up = hc.protruding.ptr<uint8_t>(v);
    float* hp = hc.height.ptr<float>(v);
    RowHeights(d, v, k, floor, noise, c.min_sigmas, rows);
    const uint8_t* ignored = ignore.empty() ? no_ignore.data() : ignore.Row(v);
    uint8_t* excluded = out->excluded.Row(v);
    uint8_t* on_floor = out->floor.Row(v);
    const float *heights = rows.height.data(), *bands = rows.band.data();
    auto [row_floor, row_protruding] =
        ClassifyRow(d, ignored, heights, bands, c, w, excluded, on_floor, up, hp, near.data());
    const auto [floor_change, protruding_change] =
        RecheckNearThresholds(near.data(), d, v, rows, k, floor, noise, c, on_floor, up, hp);
    row_floor += floor_change, row_protruding += protruding_change;
    hc.floor_pixels += row_floor;
    if (row_protruding == 0) continue;
    int first = 0, last = w - 1;
    while (up[first] == 0) ++first;
    while (up[last] == 0) --last;
    hc.u_min = std::min(hc.u_min, first), hc.u_max = std::max(hc.u_max, last);
    hc.v_min = std::min(hc.v_min, v), hc.v_max = std::max(hc.v_max, v);
  }
  return hc;
}

// 8-connected pieces of a CV_8U mask, labelled 1.. in the raster order of their first pixel
// (as cv::connectedComponents numbers them) by a flood fill from each: the mask is sparse, and
// OpenCV's labelling with statistics costs milliseconds on a whole frame.
struct Pieces {
  cv::Mat labels;  // CV_32S, 0 = background
  struct Box {
    int area = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  std::vector<Box> boxes;  // by label; boxes[0] unused
};

Pieces LabelPieces(const cv::Mat& mask) {
  Pieces p;
  p.labels = cv::Mat(mask.size(), CV_32S, cv::Scalar(0));
  p.boxes.resize(1);
  std::vector<cv::Point> stack;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    const int* labelled = p.labels.ptr<int>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (row[x] == 0 || labelled[x] != 0) continue;
      const int label = static_cast<int>(p.boxes.size());
      Pieces::Box box{0, x, y, x, y};
      p.labels.at<int>(y, x) = label;
      stack.assign(1, {x, y});
      while (!stack.empty()) {
        const cv::Point q = stack.back();
        stack.pop_back();
        ++box.area;
        box.x0 = std::min(box.x0, q.x), box.x1 = std::max(box.x1, q.x);
        box.y0 = std::min(box.y0, q.y), box.y1 = std::max(box.y1, q.y);
        for (int ny = std::max(0, q.y - 1); ny <= std::min(mask.rows - 1, q.y + 1); ++ny) {
          for (int nx = std::max(0, q.x - 1); nx <= std::min(mask.cols - 1, q.x + 1); ++nx) {
            if (mask.at<uint8_t>(ny, nx) == 0 || p.labels.at<int>(ny, nx) != 0) continue;
            p.labels.at<int>(ny, nx) = label;
            stack.push_back({nx, ny});
          }
        }
      }
      p.boxes.push_back(box);
    }
  }
  return p;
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
    // Only around the objects' boxes: the rest of the region holds no object pixel.
    cv::Rect around;
    for (const FloorObject& o : out->objects) {
      around |= cv::Rect(o.u0 - roi.x, o.v0 - roi.y, o.u1 - o.u0 + 1, o.v1 - o.v0 + 1);
    }
    const int m = c.exclusion_margin_px, size = 2 * m + 1;
    around = cv::Rect(around.x - m, around.y - m, around.width + 2 * m, around.height + 2 * m) &
             cv::Rect(0, 0, roi.width, roi.height);
    cv::Mat part = objects(around);
    cv::dilate(part, part, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size)),
               cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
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
  const Pieces pieces = LabelPieces(opened);
  const int n = static_cast<int>(pieces.boxes.size());
  std::vector<int> keep(static_cast<size_t>(n), 0);
  for (int l = 1; l < n; ++l) keep[static_cast<size_t>(l)] = pieces.boxes[l].area >= c.min_pixels;
  cv::Mat objects(roi.size(), CV_8U, cv::Scalar(0));
  const auto acc = AccumulateObjects(pieces.labels, keep, roi, depth, k, floor, hc.height, objects);
  for (int l = 1; l < n; ++l) {
    const ObjectAccumulator& a = acc[static_cast<size_t>(l)];
    if (!keep[static_cast<size_t>(l)] || a.pixels == 0) continue;
    FloorObject o;
    o.centroid = a.sum / a.pixels;
    o.width_m = a.s1 - a.s0;
    o.length_m = a.t1 - a.t0;
    o.height_m = a.top;
    o.pixels = a.pixels;
    const Pieces::Box& box = pieces.boxes[static_cast<size_t>(l)];
    o.u0 = roi.x + box.x0, o.v0 = roi.y + box.y0;
    o.u1 = roi.x + box.x1, o.v1 = roi.y + box.y1;
    out.objects.push_back(o);
  }
  out.floor_fraction = ExcludeObjects(objects, roi, c, hc.floor_pixels, &out) / image_pixels;
  return out;
}

}  // namespace cleanmap::perception
