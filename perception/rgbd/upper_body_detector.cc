#include "perception/rgbd/upper_body_detector.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "common/errors.h"
#include "common/input_files.h"
#include "perception/floor/image_io.h"

namespace cleanmap::perception {
namespace {

// ---- The template file -------------------------------------------------------------------

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

int ParseSize(std::string_view value, std::string_view key) {
  int n = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (error != std::errc() || end != value.data() + value.size() || n < 1 || n > 1000) {
    throw InvalidInput("upper-body template: " + std::string(key) + " is not a size");
  }
  return n;
}

float ParseValue(std::string_view value) {
  // from_chars for floats is not in every libstdc++ this builds on; strtof needs a terminator.
  const std::string text(value);
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v) || v < 0) {
    throw InvalidInput("upper-body template: '" + text + "' is not a depth ratio");
  }
  return v;
}

// ---- Depth, points and the floor ----------------------------------------------------------

// Per pixel: the optical-frame point (NaN where the depth is missing or out of range).
cv::Mat BackProjectAll(const DepthImage& depth, const CameraIntrinsics& k,
                       const UpperBodyConfig& config) {
  cv::Mat points(depth.height, depth.width, CV_32FC3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.height; ++v) {
    auto* row = points.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.At(u, v) / 1000.0;
      if (z < config.min_depth || z > config.max_depth) {
        row[u] = {nan, nan, nan};
        continue;
      }
      const Eigen::Vector3d p = BackProject(k, u, v, z);
      row[u] = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z()));
    }
  }
  return points;
}

Eigen::Vector3f At(const cv::Mat& points, int u, int v) {
  const cv::Vec3f& p = points.at<cv::Vec3f>(v, u);
  return {p[0], p[1], p[2]};
}

std::optional<CameraFloor> FitFloor(const cv::Mat& points, const UpperBodyConfig& config) {
  const int stride = std::max(1, config.floor_stride_px);
  std::vector<Eigen::Vector3f> sample;
  for (int v = stride / 2; v < points.rows; v += stride) {
    for (int u = stride / 2; u < points.cols; u += stride) {
      const Eigen::Vector3f p = At(points, u, v);
      if (std::isfinite(p.z()) && MayBeFloor(p, config.floor)) sample.push_back(p);
    }
  }
  return FitGroundPlane(sample, config.floor);
}

// ---- Regions of interest ------------------------------------------------------------------

struct FloorAxes {
  Eigen::Vector3d ahead, right;  // on the floor: the optical axis and x, projected
};

FloorAxes AxesOf(const CameraFloor& floor) {
  const Eigen::Vector3d& n = floor.normal;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d ahead = (z - z.dot(n) * n).normalized();
  return {ahead, ahead.cross(n).normalized()};
}

struct RegionGrid {
  cv::Mat cell_of_pixel;  // CV_32S, the grid cell a pixel falls in, -1 for none
  cv::Mat labels;         // CV_32S per cell, 0 for no region
  int regions = 0;        // labels 1..regions-1 are regions (0 is the background)
  std::vector<int> areas;
};

RegionGrid BuildRegions(const cv::Mat& points, const CameraFloor& floor, const CameraIntrinsics& k,
                        const UpperBodyConfig& c) {
  const FloorAxes axes = AxesOf(floor);
  const int cols = static_cast<int>(std::ceil(2 * c.grid_half_width / c.grid_cell));
  const int rows = static_cast<int>(std::ceil(c.grid_length / c.grid_cell));
  cv::Mat grid = cv::Mat::zeros(rows, cols, CV_32F);
  RegionGrid result{cv::Mat(points.rows, points.cols, CV_32S, cv::Scalar(-1)), {}, 0, {}};
  for (int v = 0; v < points.rows; ++v) {
    for (int u = 0; u < points.cols; ++u) {
      const Eigen::Vector3d p = At(points, u, v).cast<double>();
      const double h = floor.Height(p);
      if (!(h >= c.region_min_height && h <= c.region_max_height)) continue;  // NaN too
      const int col =
          static_cast<int>(std::floor((axes.right.dot(p) + c.grid_half_width) / c.grid_cell));
      const int row = static_cast<int>(std::floor(axes.ahead.dot(p) / c.grid_cell));
      if (col < 0 || col >= cols || row < 0 || row >= rows) continue;
      grid.at<float>(row, col) += static_cast<float>(p.z() * p.z() / c.grid_reference_depth);
      result.cell_of_pixel.at<int>(v, u) = row * cols + col;
    }
  }
  const int kernel = c.grid_kernel_cells | 1;
  cv::GaussianBlur(grid, grid, cv::Size(kernel, kernel), c.grid_sigma_cells, c.grid_sigma_cells,
                   cv::BORDER_CONSTANT);
  const double threshold = c.grid_threshold * k.fx * k.fy / (525.0 * 525.0);
  const cv::Mat mask = grid > threshold;
  cv::Mat stats, centroids;
  result.regions =
      cv::connectedComponentsWithStats(mask, result.labels, stats, centroids, 8, CV_32S);
  for (int i = 0; i < result.regions; ++i)
    result.areas.push_back(stats.at<int>(i, cv::CC_STAT_AREA));
  return result;
}

// What one region covers in the image and in depth.
struct Region {
  int min_u = std::numeric_limits<int>::max(), max_u = -1;
  int top_v = 0;
  double top_height = -std::numeric_limits<double>::infinity();
  double min_z = std::numeric_limits<double>::infinity(), max_z = -min_z;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int pixels = 0;
};

std::vector<Region> DescribeRegions(const cv::Mat& points, const CameraFloor& floor,
                                    const RegionGrid& grid) {
  std::vector<Region> regions(static_cast<size_t>(grid.regions));
  const auto* labels = grid.labels.ptr<int>();
  for (int v = 0; v < points.rows; ++v) {
    const auto* cells = grid.cell_of_pixel.ptr<int>(v);
    for (int u = 0; u < points.cols; ++u) {
      if (cells[u] < 0 || labels[cells[u]] == 0) continue;
      Region& r = regions[static_cast<size_t>(labels[cells[u]])];
      const Eigen::Vector3d p = At(points, u, v).cast<double>();
      r.min_u = std::min(r.min_u, u);
      r.max_u = std::max(r.max_u, u);
      const double h = floor.Height(p);
      if (h > r.top_height) {
        r.top_height = h;
        r.top_v = v;
      }
      r.min_z = std::min(r.min_z, p.z());
      r.max_z = std::max(r.max_z, p.z());
      r.sum += p;
      ++r.pixels;
    }
  }
  return regions;
}

// The region's box in the image, from its top to where its centre meets the floor, widened.
std::optional<cv::Rect> RegionBox(const Region& r, const CameraFloor& floor,
                                  const CameraIntrinsics& k, const cv::Size& image,
                                  double box_widen) {
  const Eigen::Vector3d centre = r.sum / r.pixels;
  const Eigen::Vector3d foot = centre - floor.Height(centre) * floor.normal;
  if (foot.z() <= 0) return std::nullopt;
  const double foot_v = k.fy * foot.y() / foot.z() + k.cy;
  const double widen = box_widen * (r.max_u - r.min_u + 1) / 2;
  const cv::Rect box(cv::Point(static_cast<int>(std::floor(r.min_u - widen)), r.top_v),
                     cv::Point(static_cast<int>(std::ceil(r.max_u + 1 + widen)),
                               static_cast<int>(std::ceil(foot_v))));
  const cv::Rect clipped = box & cv::Rect(cv::Point(0, 0), image);
  if (box.height < 10 || clipped.width < 2) return std::nullopt;  // too small to hold a head
  return cv::Rect(clipped.x, box.y, clipped.width, box.height);   // the full height: the scale
}

// ---- Matching the template ---------------------------------------------------------------

// The crop at the top of a region's box: depth in metres, zero outside the region's depth range,
// resampled so that the person is person_height_px tall. Nearest neighbour: averaging would mix
// the person's depth with the zeros around it.
struct Crop {
  cv::Mat depth;  // CV_32F
  cv::Point origin;
  double scale = 1;  // crop pixels per image pixel
};

std::optional<Crop> CropTop(const cv::Mat& points, const cv::Rect& box, const Region& r,
                            double scale, const UpperBodyConfig& c) {
  const int top = static_cast<int>(std::round(box.y - c.crop_raise * box.height));
  const cv::Rect wanted(box.x, top, box.width,
                        static_cast<int>(std::round(c.crop_height * box.height)));
  const cv::Rect area = wanted & cv::Rect(0, 0, points.cols, points.rows);
  if (area.empty()) return std::nullopt;
  const double centre = (r.min_z + r.max_z) / 2, half = (r.max_z - r.min_z + c.depth_margin) / 2;
  cv::Mat depth(area.size(), CV_32F);
  for (int v = 0; v < area.height; ++v) {
    const auto* row = points.ptr<cv::Vec3f>(area.y + v);
    auto* out = depth.ptr<float>(v);
    for (int u = 0; u < area.width; ++u) {
      const float z = row[area.x + u][2];
      out[u] = std::abs(z - centre) <= half ? z : 0.0f;  // NaN is not within
    }
  }
  const cv::Size size(std::max(1, static_cast<int>(std::round(area.width * scale))),
                      std::max(1, static_cast<int>(std::round(area.height * scale))));
  Crop crop{cv::Mat(), area.tl(), scale};
  cv::resize(depth, crop.depth, size, 0, 0, cv::INTER_NEAREST);
  return crop;
}

// One silhouette of the crop alone, padded, and opened to cut the thin bridges depth noise
// makes to what stands beside it.
struct Silhouette {
  cv::Mat depth;     // CV_32F, zero outside
  cv::Point origin;  // of its (0, 0) in the crop
};

std::vector<Silhouette> Silhouettes(const cv::Mat& crop, const UpperBodyConfig& c) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(crop > 0, labels, stats, centroids, 8, CV_32S);
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3));
  std::vector<Silhouette> out;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < c.min_component_px) continue;
    const cv::Rect r(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const int pad = c.pad_width_px / 2;
    Silhouette s{cv::Mat::zeros(r.height + c.pad_below_px, r.width + 2 * pad, CV_32F),
                 r.tl() - cv::Point(pad, 0)};
    cv::Mat mask = labels(r) == i;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cross);
    crop(r).copyTo(s.depth(cv::Rect(pad, 0, r.width, r.height)), mask);
    out.push_back(std::move(s));
  }
  return out;
}

// Heads: where the silhouette's top edge, smoothed, rises and then falls; the middle of the
// rise's plateau, at the top edge there.
std::vector<cv::Point> HeadCandidates(const cv::Mat& silhouette, const UpperBodyConfig& c) {
  cv::Mat tops(1, silhouette.cols, CV_32F);
  std::vector<int> top_row(static_cast<size_t>(silhouette.cols), silhouette.rows);
  for (int u = 0; u < silhouette.cols; ++u) {
    for (int v = 0; v < silhouette.rows; ++v) {
      if (silhouette.at<float>(v, u) > 0) {
        top_row[static_cast<size_t>(u)] = v;
        break;
      }
    }
    tops.at<float>(0, u) = static_cast<float>(silhouette.rows - top_row[static_cast<size_t>(u)]);
  }
  const int taps = std::max(3, static_cast<int>(std::round(c.head_sigma_px)) * 2 + 1);
  cv::GaussianBlur(tops, tops, cv::Size(taps, 1), c.head_sigma_px, 0, cv::BORDER_REPLICATE);
  std::vector<cv::Point> heads;
  const auto* h = tops.ptr<float>();
  constexpr float kFlat = 1e-3f;
  for (int u = 1; u + 1 < silhouette.cols; ++u) {
    if (!(h[u] > h[u - 1] + kFlat)) continue;
    int end = u;
    while (end + 1 < silhouette.cols && std::abs(h[end + 1] - h[u]) <= kFlat) ++end;
    if (end + 1 < silhouette.cols && h[end + 1] < h[u] - kFlat) {
      const int mid = (u + end) / 2;
      if (top_row[static_cast<size_t>(mid)] < silhouette.rows) {
        heads.emplace_back(mid, top_row[static_cast<size_t>(mid)]);
      }
    }
    u = end;
  }
  return heads;
}

// The median of the non-zero values in a patch, or 0.
float PatchMedian(const cv::Mat& depth, const cv::Rect& patch) {
  std::vector<float> values;
  const cv::Rect inside = patch & cv::Rect(0, 0, depth.cols, depth.rows);
  for (int v = inside.y; v < inside.y + inside.height; ++v) {
    for (int u = inside.x; u < inside.x + inside.width; ++u) {
      if (depth.at<float>(v, u) > 0) values.push_back(depth.at<float>(v, u));
    }
  }
  if (values.empty()) return 0;
  auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The window's mean squared difference from the template, its depth divided by its centre's
// median; nullopt when too little of it is inside the silhouette's image.
std::optional<double> WindowScore(const cv::Mat& depth, const cv::Mat& templ, cv::Point at,
                                  const UpperBodyConfig& c) {
  const cv::Rect window(at, templ.size());
  const cv::Rect inside = window & cv::Rect(0, 0, depth.cols, depth.rows);
  if (inside.area() <= c.min_window_area_px) return std::nullopt;
  const int m = c.median_patch_px;
  const float median =
      PatchMedian(depth, cv::Rect(at.x + (templ.cols - m) / 2, at.y + (templ.rows - m) / 2, m, m));
  if (median <= 0) return std::nullopt;
  double sum = 0;
  for (int v = 0; v < templ.rows; ++v) {
    for (int u = 0; u < templ.cols; ++u) {
      const cv::Point p(at.x + u, at.y + v);
      const float d = inside.contains(p) ? depth.at<float>(p) / median : 0.0f;
      const float e = templ.at<float>(v, u) - d;
      sum += e * e;
    }
  }
  return sum / (inside.area() + 1);
}

struct Window {
  cv::Rect box;  // in the image
  double score = 0;
  double depth = 0;  // median in the window
};

void MatchSilhouette(const Silhouette& s, const Crop& crop, const cv::Mat& templ,
                     const UpperBodyConfig& c, std::vector<Window>* windows) {
  for (const cv::Point head : HeadCandidates(s.depth, c)) {
    for (int row = 0; row < c.search_rows; ++row) {
      for (int col = 0; col < c.search_columns; ++col) {
        const cv::Point at(
            head.x - templ.cols / 2 + (col - c.search_columns / 2) * c.search_stride_px,
            head.y - c.search_above_px + row * c.search_stride_px);
        const std::optional<double> score = WindowScore(s.depth, templ, at, c);
        if (!score || *score >= c.max_score) continue;
        const cv::Point2d tl = cv::Point2d(crop.origin) + cv::Point2d(s.origin + at) / crop.scale;
        const int side = static_cast<int>(std::round(templ.cols / crop.scale));
        const cv::Rect box(static_cast<int>(std::round(tl.x)), static_cast<int>(std::round(tl.y)),
                           side, side);
        windows->push_back({box, *score, PatchMedian(s.depth, cv::Rect(at, templ.size()))});
      }
    }
  }
}

// Greedy, lowest score first: a window overlapping a kept one by more than max_overlap goes.
std::vector<Window> Suppress(std::vector<Window> windows, double max_overlap) {
  std::stable_sort(windows.begin(), windows.end(),
                   [](const Window& a, const Window& b) { return a.score < b.score; });
  std::vector<Window> kept;
  for (const Window& w : windows) {
    const bool overlaps = std::any_of(kept.begin(), kept.end(), [&](const Window& k) {
      const double common = (w.box & k.box).area();
      return common / (w.box.area() + k.box.area() - common) > max_overlap;
    });
    if (!overlaps) kept.push_back(w);
  }
  return kept;
}

cv::Mat ResampledTemplate(const DepthTemplate& t, int side) {
  const cv::Mat full(t.height, t.width, CV_32F, const_cast<float*>(t.values.data()));
  cv::Mat out;
  cv::resize(full, out, cv::Size(side, side), 0, 0, cv::INTER_AREA);
  return out;
}

void CheckInputs(const DepthImage& depth, const DepthTemplate& t, const UpperBodyConfig& c) {
  if (depth.empty()) throw InvalidInput("the depth image is empty");
  if (t.width < 1 || t.height < 1 ||
      t.values.size() != static_cast<size_t>(t.width) * static_cast<size_t>(t.height)) {
    throw std::invalid_argument("DetectUpperBodies: the template is empty");
  }
  if (!(c.grid_cell > 0 && c.grid_reference_depth > 0 && c.grid_half_width > 0 &&
        c.grid_length > 0 && c.template_side_px >= 4 && c.person_height_px >= c.template_side_px &&
        c.scales >= 1 && c.scale_step > 0 && c.search_rows >= 1 && c.search_columns >= 1)) {
    throw std::invalid_argument("UpperBodyConfig: sizes must be positive");
  }
}

}  // namespace

DepthTemplate ParseUpperBodyTemplate(std::string_view yaml) {
  DepthTemplate t;
  bool in_list = false;
  while (!yaml.empty()) {
    const size_t eol = std::min(yaml.find('\n'), yaml.size());
    const std::string_view line = Trim(yaml.substr(0, eol));
    yaml.remove_prefix(std::min(eol + 1, yaml.size()));
    if (line.empty() || line.front() == '#') continue;
    if (line.starts_with("- ") && in_list) {
      t.values.push_back(ParseValue(Trim(line.substr(2))));
    } else if (line.starts_with("x_size:")) {
      t.width = ParseSize(Trim(line.substr(7)), "x_size");
    } else if (line.starts_with("y_size:")) {
      t.height = ParseSize(Trim(line.substr(7)), "y_size");
    } else {
      in_list = line == "upper_body_template:";
    }
  }
  if (t.width == 0 || t.height == 0 ||
      t.values.size() != static_cast<size_t>(t.width) * static_cast<size_t>(t.height)) {
    throw InvalidInput("upper-body template: x_size times y_size values are needed, found " +
                       std::to_string(t.values.size()));
  }
  return t;
}

DepthTemplate ReadUpperBodyTemplate(const std::string& path) {
  RequireInputFile(path, 16 << 20);  // the reference's is 0.3 MB
  return ParseUpperBodyTemplate(ReadFileBytes(path));
}

UpperBodies DetectUpperBodies(const DepthImage& depth, const CameraIntrinsics& k,
                              const DepthTemplate& upper_body, const UpperBodyConfig& c) {
  CheckInputs(depth, upper_body, c);
  UpperBodies result;
  const cv::Mat points = BackProjectAll(depth, k, c);
  result.floor = FitFloor(points, c);
  if (!result.floor) return result;
  const CameraFloor& floor = *result.floor;
  const RegionGrid grid = BuildRegions(points, floor, k, c);
  const std::vector<Region> regions = DescribeRegions(points, floor, grid);
  std::vector<cv::Mat> templates;  // one per scale, the same for every region
  for (int s = 0; s < c.scales; ++s) {
    const int side = static_cast<int>(std::round(c.template_side_px * std::pow(c.scale_step, s)));
    templates.push_back(ResampledTemplate(upper_body, side));
  }
  std::vector<Window> windows;
  for (int i = 1; i < grid.regions; ++i) {
    const Region& r = regions[static_cast<size_t>(i)];
    if (grid.areas[static_cast<size_t>(i)] < c.min_region_cells || r.pixels == 0) continue;
    if (r.top_height < c.min_top_height || r.top_height > c.max_top_height) continue;
    const std::optional<cv::Rect> box = RegionBox(r, floor, k, points.size(), c.box_widen);
    if (!box) continue;
    ++result.regions;
    for (int s = 0; s < c.scales; ++s) {
      const cv::Mat& templ = templates[static_cast<size_t>(s)];
      const double scale = c.person_height_px * std::pow(c.scale_step, s) / box->height;
      const std::optional<Crop> crop = CropTop(points, *box, r, scale, c);
      if (!crop) continue;
      for (const Silhouette& sil : Silhouettes(crop->depth, c)) {
        MatchSilhouette(sil, *crop, templ, c, &windows);
      }
    }
  }
  for (const Window& w : Suppress(std::move(windows), c.max_overlap)) {
    UpperBody body{w.box.x, w.box.y, w.box.width, w.score, Eigen::Vector3d::Zero(), 0};
    body.position =
        BackProject(k, w.box.x + w.box.width / 2.0, w.box.y + w.box.height / 2.0, w.depth);
    body.height = floor.Height(body.position);
    result.detections.push_back(body);
  }
  return result;
}

}  // namespace cleanmap::perception
