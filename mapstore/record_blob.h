// Packs arrays of small records (track points, poses, dirt observations) into BLOBs of
// little-endian float64 fields, the storage form of raw mission data: one row per chunk instead of
// one per sample keeps ingest at hundreds of thousands of samples per second.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "mapstore/limits.h"
#include "mapstore/types.h"

namespace cleanmap::mapstore {

template <typename T>
struct RecordFields;

template <>
struct RecordFields<maps::TrackPoint> {
  static constexpr size_t kCount = 3;
  static std::array<double, kCount> To(const maps::TrackPoint& p) { return {p.t, p.x, p.y}; }
  static maps::TrackPoint From(const std::array<double, kCount>& v) { return {v[0], v[1], v[2]}; }
};

template <>
struct RecordFields<maps::Pose> {
  static constexpr size_t kCount = 4;
  static std::array<double, kCount> To(const maps::Pose& p) { return {p.t, p.x, p.y, p.yaw}; }
  static maps::Pose From(const std::array<double, kCount>& v) { return {v[0], v[1], v[2], v[3]}; }
};

template <>
struct RecordFields<maps::DirtObservation> {
  static constexpr size_t kCount = 6;
  static std::array<double, kCount> To(const maps::DirtObservation& o) {
    return {o.t, o.x, o.y, o.score, o.dirty ? 1.0 : 0.0, static_cast<double>(o.samples)};
  }
  static maps::DirtObservation From(const std::array<double, kCount>& v) {
    // A damaged file could hold any double here: converting one out of int's range is undefined.
    if (!(v[5] >= 1.0 && v[5] <= kMaxDirtSamples)) {
      throw StorageError("stored dirt observation with a sample count outside 1.." +
                         std::to_string(kMaxDirtSamples));
    }
    return {v[0], v[1], v[2], v[3], v[4] != 0.0, static_cast<int>(v[5])};
  }
};

// Dirt observations as stored before they carried their sample count (5 fields): one vote each.
struct DirtObservationV6 {
  maps::DirtObservation record;
};

template <>
struct RecordFields<DirtObservationV6> {
  static constexpr size_t kCount = 5;
  static DirtObservationV6 From(const std::array<double, kCount>& v) {
    return {maps::DirtObservation{v[0], v[1], v[2], v[3], v[4] != 0.0, 1}};
  }
};

template <>
struct RecordFields<maps::Detection> {
  static constexpr size_t kCount = 11;
  static std::array<double, kCount> To(const maps::Detection& d) {
    return {d.t,
            d.x,
            d.y,
            d.z,
            d.probability,
            d.sensor_x,
            d.sensor_y,
            d.sensor_yaw,
            d.height,
            d.legs_reflectivity,
            d.torso_reflectivity};
  }
  static maps::Detection From(const std::array<double, kCount>& v) {
    return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10]};
  }
};

// Detections as stored before they carried an appearance (8 fields).
struct DetectionV4 {
  maps::Detection record;
};

template <>
struct RecordFields<DetectionV4> {
  static constexpr size_t kCount = 8;
  static DetectionV4 From(const std::array<double, kCount>& v) {
    return {maps::Detection{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]}};
  }
};

template <>
struct RecordFields<maps::FloorObjectSighting> {
  static constexpr size_t kCount = 6;
  static std::array<double, kCount> To(const maps::FloorObjectSighting& o) {
    return {o.t, o.x, o.y, o.width, o.length, o.height};
  }
  static maps::FloorObjectSighting From(const std::array<double, kCount>& v) {
    return {v[0], v[1], v[2], v[3], v[4], v[5]};
  }
};

// Detections as schema version 3 stored them: without a sensor pose.
struct DetectionV3 {
  maps::Detection record;
};

template <>
struct RecordFields<DetectionV3> {
  static constexpr size_t kCount = 5;
  static DetectionV3 From(const std::array<double, kCount>& v) {
    return {maps::Detection{v[0], v[1], v[2], v[3], v[4]}};
  }
};

// 64-bit FNV-1a: a stable digest of a chunk's bytes (its identity in the chunk tables).
inline int64_t ChunkDigest(std::string_view bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return static_cast<int64_t>(h);
}

template <typename T>
std::string PackRecords(std::span<const T> records) {
  using F = RecordFields<T>;
  constexpr size_t kBytes = F::kCount * sizeof(double);
  std::string blob(records.size() * kBytes, '\0');
  for (size_t k = 0; k < records.size(); ++k) {
    const auto fields = F::To(records[k]);
    std::memcpy(blob.data() + k * kBytes, fields.data(), kBytes);
  }
  return blob;
}

// Appends the records of one BLOB to `out`; StorageError if its size is not a whole number.
template <typename T>
void UnpackRecords(std::string_view blob, std::vector<T>* out) {
  using F = RecordFields<T>;
  constexpr size_t kBytes = F::kCount * sizeof(double);
  if (blob.size() % kBytes != 0) throw StorageError("stored record chunk is truncated");
  std::array<double, F::kCount> fields;
  for (size_t offset = 0; offset < blob.size(); offset += kBytes) {
    std::memcpy(fields.data(), blob.data() + offset, kBytes);
    out->push_back(F::From(fields));
  }
}

}  // namespace cleanmap::mapstore
