#include "maps/presence_moments.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

constexpr size_t kGramSize =
    static_cast<size_t>(PresenceMoments::kFeatures) * (PresenceMoments::kFeatures + 1) / 2;
constexpr char kMagic[4] = {'P', 'M', '1', '\0'};

// The fold's arrays in the order they are encoded.
std::array<const std::vector<double>*, 6> Arrays(const PresenceMoments::Fold& f) {
  return {&f.gram, &f.rhs, &f.slot_w, &f.slot_wy, &f.slot_wyy, &f.slot_samples};
}
std::array<std::vector<double>*, 6> Arrays(PresenceMoments::Fold& f) {
  return {&f.gram, &f.rhs, &f.slot_w, &f.slot_wy, &f.slot_wyy, &f.slot_samples};
}

void AppendDoubles(const std::vector<double>& values, std::string* out) {
  out->append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
}

}  // namespace

std::complex<double> HarmonicRotor(double t, double period, int k) {
  const double cycle = std::fmod(std::fmod(t, period) + period, period) / period;
  const double angle = 2.0 * M_PI * std::fmod(cycle * k, 1.0);
  return {std::cos(angle), -std::sin(angle)};
}

PresenceMoments::PresenceMoments(int slot_count) : slot_count_(std::max(0, slot_count)) {
  const auto slots = static_cast<size_t>(slot_count_);
  for (Fold& f : folds_) {
    f.gram.assign(kGramSize, 0.0);
    f.rhs.assign(kFeatures, 0.0);
    for (std::vector<double>* v : {&f.slot_w, &f.slot_wy, &f.slot_wyy, &f.slot_samples}) {
      v->assign(slots, 0.0);
    }
  }
}

bool PresenceMoments::Empty() const {
  double samples = 0.0;
  for (const Fold& f : folds_) {
    for (const double n : f.slot_samples) samples += n;
  }
  return samples < 0.5;
}

int PresenceMoments::FoldOf(double t) {
  const auto day = static_cast<int64_t>(std::floor(t / 86400.0));
  return static_cast<int>(((day % kFolds) + kFolds) % kFolds);
}

size_t PresenceMoments::GramIndex(int row, int col) {
  // Rows 0..row-1 hold kFeatures, kFeatures - 1, ... values.
  const auto r = static_cast<size_t>(row);
  return r * kFeatures - r * (r - 1) / 2 + static_cast<size_t>(col - row);
}

void PresenceMoments::Features(double t, double* x) {
  x[0] = 1.0;
  for (int k = 1; k <= kHarmonics; ++k) {
    const std::complex<double> r = HarmonicRotor(t, kWeekSeconds, k);
    x[2 * k - 1] = r.real();  // cos w t
    x[2 * k] = -r.imag();     // sin w t
  }
}

void PresenceMoments::Add(const ZonePresenceSample& s, bool open, double sign) {
  if (s.slot < 0 || s.slot >= slot_count_ || !(s.weight > 0) || !std::isfinite(s.value) ||
      !std::isfinite(s.t)) {
    return;
  }
  Fold& f = folds_[static_cast<size_t>(FoldOf(s.t))];
  const double w = sign * s.weight, wy = w * s.value;
  const auto slot = static_cast<size_t>(s.slot);
  f.slot_w[slot] += w;
  f.slot_wy[slot] += wy;
  f.slot_wyy[slot] += wy * s.value;
  f.slot_samples[slot] += sign;
  if (!open) return;
  double x[kFeatures];
  Features(s.t, x);
  size_t i = 0;
  for (int r = 0; r < kFeatures; ++r) {
    f.rhs[static_cast<size_t>(r)] += wy * x[r];
    const double wx = w * x[r];
    for (int c = r; c < kFeatures; ++c) f.gram[i++] += wx * x[c];
  }
  f.open_yy += wy * s.value;
  f.open_samples += sign;
  // 1970-01-01 was a Thursday.
  const auto day = static_cast<int64_t>(std::floor(s.t / 86400.0));
  f.open_weekday_w[static_cast<size_t>(((day + 3) % 7 + 7) % 7)] += w;
}

std::string PresenceMoments::Encode() const {
  std::string out(kMagic, sizeof kMagic);
  const auto slots = static_cast<int32_t>(slot_count_);
  out.append(reinterpret_cast<const char*>(&slots), sizeof slots);
  for (const Fold& f : folds_) {
    for (const std::vector<double>* v : Arrays(f)) AppendDoubles(*v, &out);
    AppendDoubles({f.open_yy, f.open_samples}, &out);
    AppendDoubles({f.open_weekday_w.begin(), f.open_weekday_w.end()}, &out);
  }
  return out;
}

PresenceMoments PresenceMoments::Decode(std::string_view data) {
  int32_t slots = 0;
  if (data.size() < sizeof kMagic + sizeof slots ||
      std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) {
    throw InvalidInput("not a zone's presence moments");
  }
  std::memcpy(&slots, data.data() + sizeof kMagic, sizeof slots);
  if (slots < 0 || slots > 7 * 24 * 60) throw InvalidInput("presence moments: bad slot count");
  PresenceMoments m(slots);
  const size_t per_fold = kGramSize + kFeatures + 4 * static_cast<size_t>(slots) + 2 + 7;
  if (data.size() != sizeof kMagic + sizeof slots + kFolds * per_fold * sizeof(double)) {
    throw InvalidInput("presence moments: wrong size");
  }
  const char* p = data.data() + sizeof kMagic + sizeof slots;
  auto read = [&p](double* dst, size_t n) {
    std::memcpy(dst, p, n * sizeof(double));
    p += n * sizeof(double);
  };
  for (Fold& f : m.folds_) {
    for (std::vector<double>* v : Arrays(f)) read(v->data(), v->size());
    read(&f.open_yy, 1);
    read(&f.open_samples, 1);
    read(f.open_weekday_w.data(), 7);
  }
  return m;
}

}  // namespace cleanmap::maps
