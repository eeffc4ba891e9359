#include "perception/lidar/pcd_parser.h"

#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

constexpr uint64_t kMaxPoints = uint64_t{1} << 26;  // 67 M points: far beyond any lidar scan

struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
};

std::vector<std::string> Words(std::string_view line) {
  std::vector<std::string> words;
  std::istringstream in{std::string(line)};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

uint64_t Unsigned(const std::string& text, const std::string& what) {
  uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) throw InvalidInput(what);
  return v;
}

// One value of `field` at `p` (little-endian, as PCL writes) as float.
float Value(const Field& field, const char* p) {
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<float>(v);
  };
  switch (field.type) {
    case 'F':
      return field.size == 8 ? load(double{}) : load(float{});
    case 'I':
      return field.size == 1   ? load(int8_t{})
             : field.size == 2 ? load(int16_t{})
             : field.size == 4 ? load(int32_t{})
                               : load(int64_t{});
    default:
      return field.size == 1   ? load(uint8_t{})
             : field.size == 2 ? load(uint16_t{})
             : field.size == 4 ? load(uint32_t{})
                               : load(uint64_t{});
  }
}

// The four bytes of a packed colour field (PCL: 0x00RRGGBB, or 0xAARRGGBB for rgba).
uint32_t RawBits(const char* p) {
  uint32_t bits = 0;
  std::memcpy(&bits, p, 4);
  return bits;
}

}  // namespace

std::string LzfDecompress(std::string_view in, size_t size, const std::string& source) {
  std::string out;
  out.reserve(size);
  size_t ip = 0;
  auto bad = [&source] { return InvalidInput(source + ": corrupt LZF data in the PCD"); };
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const size_t length = ctrl + 1;
      if (ip + length > in.size() || out.size() + length > size) throw bad();
      out.append(in.substr(ip, length));
      ip += length;
      continue;
    }
    size_t length = ctrl >> 5;  // a back reference
    if (length == 7) {
      if (ip >= in.size()) throw bad();
      length += static_cast<unsigned char>(in[ip++]);
    }
    if (ip >= in.size()) throw bad();
    const size_t distance = ((ctrl & 0x1f) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
    length += 2;
    if (distance > out.size() || out.size() + length > size) throw bad();
    const size_t from = out.size() - distance;
    for (size_t k = 0; k < length; ++k) out.push_back(out[from + k]);  // may overlap itself
  }
  if (out.size() != size) throw bad();
  return out;
}

namespace {

InvalidInput NotPcd(const std::string& source, const std::string& why) {
  return InvalidInput(source + ": not a PCD file (" + why + ")");
}

struct PcdHeader {
  std::vector<Field> fields;
  uint64_t width = 0, height = 1, points = 0;
  bool have_points = false;
  std::string data;  // ascii, binary or binary_compressed
  size_t data_start = 0;
};

// SIZE, TYPE or COUNT: one value per field.
void ParseFieldProperty(const std::vector<std::string>& w, const std::string& source,
                        std::vector<Field>& fields) {
  const std::string& key = w[0];
  const size_t n = w.size() - 1;
  if (n != fields.size()) throw NotPcd(source, key + " does not list one value per field");
  for (size_t k = 0; k < n; ++k) {
    if (key == "TYPE") {
      if (w[k + 1].size() != 1 || std::string("FIU").find(w[k + 1][0]) == std::string::npos)
        throw NotPcd(source, "TYPE must be F, I or U");
      fields[k].type = w[k + 1][0];
    } else {
      const uint64_t v = Unsigned(w[k + 1], source + ": bad " + key);
      if (key == "SIZE" && v != 1 && v != 2 && v != 4 && v != 8) throw NotPcd(source, "bad SIZE");
      if (key == "COUNT" && (v < 1 || v > 4096)) throw NotPcd(source, "bad COUNT");
      (key == "SIZE" ? fields[k].size : fields[k].count) = static_cast<int>(v);
    }
  }
}

// The header lines up to and including DATA.
PcdHeader ParseHeader(std::string_view bytes, const std::string& source) {
  PcdHeader h;
  size_t pos = 0;
  while (h.data.empty()) {
    if (pos >= bytes.size()) throw NotPcd(source, "no DATA line");
    size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    const std::vector<std::string> w = Words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const size_t n = w.size() - 1;
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      h.fields.assign(n, Field{});
      for (size_t k = 0; k < n; ++k) h.fields[k].name = w[k + 1];
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      ParseFieldProperty(w, source, h.fields);
    } else if (key == "WIDTH" && n == 1) {
      h.width = Unsigned(w[1], source + ": bad WIDTH");
    } else if (key == "HEIGHT" && n == 1) {
      h.height = Unsigned(w[1], source + ": bad HEIGHT");
    } else if (key == "POINTS" && n == 1) {
      h.points = Unsigned(w[1], source + ": bad POINTS");
      h.have_points = true;
    } else if (key == "DATA" && n == 1) {
      h.data = w[1];
    } else {
      throw NotPcd(source, "unexpected header line '" + std::string(line.substr(0, 40)) + "'");
    }
  }
  h.data_start = pos;
  return h;
}

void CheckHeader(PcdHeader& h, const std::string& source) {
  if (h.fields.empty()) throw NotPcd(source, "the PCD header has no FIELDS");
  if (!h.have_points) h.points = h.width * h.height;
  if (h.width > kMaxPoints || h.height > kMaxPoints || h.points != h.width * h.height ||
      h.points > kMaxPoints)
    throw NotPcd(source, "the PCD header's WIDTH x HEIGHT and POINTS disagree or are too large");
  for (const Field& f : h.fields) {
    if (f.type == 'F' && f.size != 4 && f.size != 8) {
      throw NotPcd(source, "float fields are 4 or 8 bytes");
    }
  }
}

// Where x, y, z (and intensity and colour) are: field indexes (-1: absent) and byte offsets in a
// point.
struct PointLayout {
  int ix = -1, iy = -1, iz = -1, ii = -1, irgb = -1;
  std::vector<size_t> offset;
  size_t step = 0;  // bytes per point

  bool Wanted(int k) const { return k == ix || k == iy || k == iz || k == ii || k == irgb; }
  static void SetRgb(PcdPoint& p, uint32_t bits) {
    p.r = static_cast<uint8_t>(bits >> 16);
    p.g = static_cast<uint8_t>(bits >> 8);
    p.b = static_cast<uint8_t>(bits);
  }
  void Set(PcdPoint& p, int field, float v) const {
    if (field == ix) p.x = v;
    if (field == iy) p.y = v;
    if (field == iz) p.z = v;
    if (field == ii) p.intensity = v;
  }
};

PointLayout LayoutOf(const std::vector<Field>& fields, const std::string& source) {
  PointLayout l;
  for (size_t k = 0; k < fields.size(); ++k) {
    const std::string& name = fields[k].name;
    const int index = static_cast<int>(k);
    if (name == "x") l.ix = index;
    if (name == "y") l.iy = index;
    if (name == "z") l.iz = index;
    if (name == "intensity") l.ii = index;
    if ((name == "rgb" || name == "rgba") && fields[k].size == 4 && fields[k].count == 1) {
      l.irgb = index;
    }
  }
  if (l.ix < 0 || l.iy < 0 || l.iz < 0) throw NotPcd(source, "the PCD file has no x/y/z fields");
  l.offset.resize(fields.size());
  for (size_t k = 0; k < fields.size(); ++k) {
    l.offset[k] = l.step;
    l.step += static_cast<size_t>(fields[k].size) * static_cast<size_t>(fields[k].count);
  }
  return l;
}

// A colour field written as text: PCL writes a float field's bits as the float they make, an
// unsigned one as the integer.
uint32_t AsciiRgb(std::string_view text, const Field& field, const std::string& source) {
  const char* end = text.data() + text.size();
  if (field.type == 'F') {
    float v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end) throw NotPcd(source, "a PCD colour is not a number");
    uint32_t bits = 0;
    std::memcpy(&bits, &v, 4);
    return bits;
  }
  uint32_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end) throw NotPcd(source, "a PCD colour is not a number");
  return v;
}

void ReadAscii(std::string_view body, const PcdHeader& h, const PointLayout& l,
               const std::string& source, std::vector<PcdPoint>& out) {
  size_t at = 0;
  for (size_t i = 0; i < h.points; ++i) {
    for (size_t k = 0; k < h.fields.size(); ++k) {
      for (int c = 0; c < h.fields[k].count; ++c) {
        while (at < body.size() && std::isspace(static_cast<unsigned char>(body[at]))) ++at;
        size_t end = at;
        while (end < body.size() && !std::isspace(static_cast<unsigned char>(body[end]))) ++end;
        if (end == at) throw NotPcd(source, "the PCD data ends before point " + std::to_string(i));
        if (static_cast<int>(k) == l.irgb) {
          l.SetRgb(out[i], AsciiRgb(body.substr(at, end - at), h.fields[k], source));
          at = end;
          continue;
        }
        float v = 0;
        const auto [ptr, ec] = std::from_chars(body.data() + at, body.data() + end, v);
        if (ec == std::errc::result_out_of_range) {
          v = std::numeric_limits<float>::infinity();
        } else if (ec != std::errc() || ptr != body.data() + end) {
          throw NotPcd(source, "a PCD value of point " + std::to_string(i) + " is not a number");
        }
        if (c == 0) l.Set(out[i], static_cast<int>(k), v);
        at = end;
      }
    }
  }
}

void ReadBinary(std::string_view body, const PcdHeader& h, const PointLayout& l,
                const std::string& source, std::vector<PcdPoint>& out) {
  if (body.size() < h.points * l.step) {
    throw NotPcd(source, "the PCD data is shorter than its header says");
  }
  for (size_t i = 0; i < h.points; ++i) {
    for (const int k : {l.ix, l.iy, l.iz, l.ii}) {
      if (k < 0) continue;
      const auto f = static_cast<size_t>(k);
      l.Set(out[i], k, Value(h.fields[f], body.data() + i * l.step + l.offset[f]));
    }
    if (l.irgb >= 0) {
      const auto f = static_cast<size_t>(l.irgb);
      l.SetRgb(out[i], RawBits(body.data() + i * l.step + l.offset[f]));
    }
  }
}

void ReadCompressed(std::string_view body, const PcdHeader& h, const PointLayout& l,
                    const std::string& source, std::vector<PcdPoint>& out) {
  if (body.size() < 8) throw NotPcd(source, "the compressed PCD data has no sizes");
  uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, body.data(), 4);
  std::memcpy(&uncompressed, body.data() + 4, 4);
  if (uncompressed != h.points * l.step || compressed > body.size() - 8)
    throw NotPcd(source, "the compressed PCD sizes do not match its header");
  const std::string raw = LzfDecompress(body.substr(8, compressed), uncompressed, source);
  // Field by field: all points' values of a field are stored together.
  size_t field_start = 0;
  for (size_t f = 0; f < h.fields.size(); ++f) {
    const size_t stride = static_cast<size_t>(h.fields[f].size) * h.fields[f].count;
    const int k = static_cast<int>(f);
    if (k == l.irgb) {
      for (size_t i = 0; i < h.points; ++i)
        l.SetRgb(out[i], RawBits(raw.data() + field_start + i * stride));
    } else if (l.Wanted(k)) {
      for (size_t i = 0; i < h.points; ++i)
        l.Set(out[i], k, Value(h.fields[f], raw.data() + field_start + i * stride));
    }
    field_start += stride * h.points;
  }
}

}  // namespace

std::vector<PcdPoint> ParsePcd(std::string_view bytes, const std::string& source) {
  return ParseOrganisedPcd(bytes, source).points;
}

PcdCloud ParseOrganisedPcd(std::string_view bytes, const std::string& source) {
  PcdHeader header = ParseHeader(bytes, source);
  CheckHeader(header, source);
  const PointLayout layout = LayoutOf(header.fields, source);
  const std::string_view body =
      header.data_start <= bytes.size() ? bytes.substr(header.data_start) : std::string_view();
  std::vector<PcdPoint> out(header.points);
  if (header.data == "ascii") {
    ReadAscii(body, header, layout, source, out);
  } else if (header.data == "binary") {
    ReadBinary(body, header, layout, source, out);
  } else if (header.data == "binary_compressed") {
    ReadCompressed(body, header, layout, source, out);
  } else {
    throw NotPcd(source, "unknown PCD DATA encoding '" + header.data + "'");
  }
  return {header.width, header.height, layout.irgb >= 0, std::move(out)};
}

}  // namespace cleanmap::perception
