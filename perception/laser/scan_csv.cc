#include "perception/laser/scan_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/errors.h"
#include "common/input_files.h"

namespace cleanmap::perception {
namespace {

constexpr size_t kMaxBeams = 100000;
constexpr size_t kMaxLegs = 1000;

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string_view f =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r'))
      f.remove_suffix(1);
    fields.push_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

class RowReader {
 public:
  RowReader(std::vector<std::string_view> fields, size_t line)
      : fields_(std::move(fields)), line_(line) {}
  size_t remaining() const { return fields_.size() - next_; }
  std::string_view Text() {
    Need(1);
    return fields_[next_++];
  }
  double Number(bool allow_non_finite = false) {
    const std::string_view f = Text();
    if (allow_non_finite) {
      if (f == "inf" || f == "+inf" || f == "Inf") return std::numeric_limits<double>::infinity();
      if (f == "-inf" || f == "-Inf") return -std::numeric_limits<double>::infinity();
      if (f == "nan" || f == "NaN" || f == "-nan") return std::numeric_limits<double>::quiet_NaN();
    }
    double v = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(v)) {
      Fail("'" + std::string(f) + "' is not a number");
    }
    return v;
  }
  size_t Count(size_t max) {
    const double v = Number();
    if (v < 0 || v != std::floor(v) || v > static_cast<double>(max)) {
      Fail("a count must be a whole number up to " + std::to_string(max));
    }
    return static_cast<size_t>(v);
  }
  void Need(size_t n) {
    if (remaining() < n) Fail("the row ends early");
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InvalidInput("scan CSV line " + std::to_string(line_) + ": " + what);
  }

 private:
  std::vector<std::string_view> fields_;
  size_t next_ = 0;
  size_t line_;
};

}  // namespace

std::vector<LabelledScan> ReadScanCsv(std::istream& in, bool labelled) {
  std::vector<LabelledScan> scans;
  std::string line;
  size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    RowReader row(SplitFields(line), number);
    LabelledScan out;
    LaserScan& s = out.scan;
    const double sec = row.Number(), nsec = row.Number();
    s.t = sec + nsec * 1e-9;
    row.Text();  // frame id
    s.angle_min = row.Number();
    row.Number();  // angle_max: implied by the count
    s.angle_increment = row.Number();
    row.Number();  // time_increment
    row.Number();  // scan_time
    s.range_min = row.Number();
    s.range_max = row.Number();
    if (!(s.angle_increment > 0)) row.Fail("angle_increment must be positive");
    if (!(s.range_max > s.range_min) || s.range_min < 0) row.Fail("range_min/range_max");
    if (labelled) {
      const size_t legs = row.Count(kMaxLegs);
      row.Need(2 * legs);
      for (size_t k = 0; k < legs; ++k) {
        const double x = row.Number(), y = row.Number();
        out.legs.emplace_back(x, y);
      }
    }
    const size_t n = row.Count(kMaxBeams);
    if (row.remaining() != n) {
      row.Fail("n_ranges is " + std::to_string(n) + " but the row has " +
               std::to_string(row.remaining()) + " ranges");
    }
    s.ranges.reserve(n);
    for (size_t k = 0; k < n; ++k) s.ranges.push_back(static_cast<float>(row.Number(true)));
    scans.push_back(std::move(out));
  }
  return scans;
}

std::vector<LabelledScan> ReadScanCsvFile(const std::string& path, bool labelled) {
  RequireInputFile(path, kMaxTableFileBytes);
  std::ifstream in(path);
  if (!in) throw InvalidInput("cannot open scan file " + path);
  return ReadScanCsv(in, labelled);
}

std::string FormatScanCsvRow(const LaserScan& scan, const std::string& frame_id) {
  std::ostringstream row;
  row.precision(10);
  double sec = std::floor(scan.t);
  auto nsec = std::llround((scan.t - sec) * 1e9);
  if (nsec >= 1000000000) {  // rounding reached the next second
    sec += 1;
    nsec -= 1000000000;
  }
  const double angle_max =
      scan.angle_min +
      static_cast<double>(scan.ranges.empty() ? 0 : scan.ranges.size() - 1) * scan.angle_increment;
  row << static_cast<int64_t>(sec) << "," << nsec << "," << frame_id << "," << scan.angle_min << ","
      << angle_max << "," << scan.angle_increment << ",0,0," << scan.range_min << ","
      << scan.range_max << "," << scan.ranges.size();
  row.precision(5);
  for (float r : scan.ranges) {
    row << ",";
    if (std::isfinite(r))
      row << r;
    else
      row << (std::isnan(r) ? "nan" : "inf");
  }
  return row.str();
}

}  // namespace cleanmap::perception
