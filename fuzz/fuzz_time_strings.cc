// Time and slot strings from query parameters and bodies: RFC 3339 instants, Unix seconds, ISO
// 8601 durations, slot labels, local dates and daily windows. Each parser returns nullopt or a
// value it can print back; none may crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/time_format.h"
#include "maps/local_time.h"
#include "maps/time_slots.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  using namespace cleanmap::maps;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto t = ParseRfc3339(text)) {
    if (*t > -1e12 && *t < 1e12) (void)FormatRfc3339(*t);
  }
  (void)ParseInstant(text);
  (void)ParseIsoDuration(text);
  (void)ParseLocalDate(text);
  (void)ParseDailyWindow(text);
  static const SlotScheme hourly("Europe/Rome", 60), half_hourly("UTC", 30);
  if (const auto slot = hourly.ParseLabel(text)) (void)hourly.Label(*slot);
  (void)half_hourly.ParseLabel(text);
  return 0;
}
