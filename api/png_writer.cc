#include "api/png_writer.h"

#include <zlib.h>

#include <stdexcept>

namespace cleanmap::api {
namespace {

void PutU32(std::string& out, uint32_t v) {
  out += static_cast<char>(v >> 24);
  out += static_cast<char>(v >> 16);
  out += static_cast<char>(v >> 8);
  out += static_cast<char>(v);
}

void Chunk(std::string& out, const char type[4], const std::string& data) {
  PutU32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.append(type, 4);
  out += data;
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(out.data() + start),
                          static_cast<uInt>(out.size() - start));
  PutU32(out, static_cast<uint32_t>(crc));
}

}  // namespace

std::string EncodePalettePng(int width, int height, const std::vector<uint8_t>& indices,
                             const std::vector<PaletteEntry>& palette, int deflate_level) {
  if (width < 1 || height < 1 || indices.size() != size_t(width) * size_t(height) ||
      palette.empty() || palette.size() > 256) {
    throw std::invalid_argument("EncodePalettePng: bad image or palette size");
  }
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  PutU32(header, static_cast<uint32_t>(width));
  PutU32(header, static_cast<uint32_t>(height));
  header += std::string("\x08\x03\x00\x00\x00", 5);  // 8-bit, palette, deflate, no filter/interlace
  Chunk(png, "IHDR", header);
  std::string plte, trns;
  bool any_alpha = false;
  for (const PaletteEntry& p : palette) {
    plte += static_cast<char>(p.r);
    plte += static_cast<char>(p.g);
    plte += static_cast<char>(p.b);
    trns += static_cast<char>(p.a);
    any_alpha = any_alpha || p.a != 255;
  }
  Chunk(png, "PLTE", plte);
  if (any_alpha) Chunk(png, "tRNS", trns);

  // Scanlines, each with filter type 0 (None): indices of a colour map do not predict well.
  std::string raw;
  raw.reserve(size_t(height) * (size_t(width) + 1));
  for (int y = 0; y < height; ++y) {
    raw += '\0';
    raw.append(reinterpret_cast<const char*>(indices.data()) + size_t(y) * size_t(width),
               size_t(width));
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                deflate_level) != Z_OK) {
    throw std::runtime_error("deflate failed");
  }
  packed.resize(packed_size);
  Chunk(png, "IDAT", packed);
  Chunk(png, "IEND", "");
  return png;
}

}  // namespace cleanmap::api
