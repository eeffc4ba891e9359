#include "common/time_format.h"

#include <gtest/gtest.h>

namespace cleanmap {
namespace {

TEST(TimeFormatTest, ParsesRfc3339WithOffsetsAndFractions) {
  EXPECT_DOUBLE_EQ(*ParseRfc3339("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(*ParseRfc3339("2026-12-13T09:35:18Z"), 1797154518.0);
  EXPECT_DOUBLE_EQ(*ParseRfc3339("2026-12-13T10:35:18+01:00"), 1797154518.0);
  EXPECT_DOUBLE_EQ(*ParseRfc3339("2026-12-13T04:05:18.250-05:30"), 1797154518.25);
  EXPECT_DOUBLE_EQ(*ParseRfc3339("2024-02-29T00:00:00Z"), 1709164800.0);
  EXPECT_DOUBLE_EQ(*ParseRfc3339("1969-12-31T23:59:59Z"), -1.0);
}

TEST(TimeFormatTest, RejectsMalformedInstants) {
  for (const char* bad : {"2026-13-01T00:00:00Z", "2026-02-29T00:00:00Z", "2026-01-01T24:00:00Z",
                          "2026-01-01T00:00:00", "2026-01-01", "2026-01-01T00:00:00.Z",
                          "2026-01-01T00:00:00+1:00", "2026-01-01T00:00:00Zjunk", ""}) {
    EXPECT_FALSE(ParseRfc3339(bad)) << bad;
  }
  EXPECT_FALSE(ParseInstant("nan"));
  EXPECT_FALSE(ParseInstant("inf"));
  EXPECT_FALSE(ParseInstant("12abc"));
}

TEST(TimeFormatTest, AcceptsUnixSeconds) {
  EXPECT_DOUBLE_EQ(*ParseInstant("1797154518.5"), 1797154518.5);
  EXPECT_DOUBLE_EQ(*ParseInstant("-3"), -3.0);
  EXPECT_DOUBLE_EQ(*ParseInstant("2026-12-13T09:35:18Z"), 1797154518.0);
}

TEST(TimeFormatTest, ParsesIsoDurations) {
  EXPECT_DOUBLE_EQ(*ParseIsoDuration("PT45M"), 2700);
  EXPECT_DOUBLE_EQ(*ParseIsoDuration("PT1H30M"), 5400);
  EXPECT_DOUBLE_EQ(*ParseIsoDuration("P1DT2H"), 93600);
  EXPECT_DOUBLE_EQ(*ParseIsoDuration("PT90S"), 90);
  EXPECT_DOUBLE_EQ(*ParseIsoDuration("PT0.5H"), 1800);
  for (const char* bad : {"", "P", "PT", "45M", "PT45", "PT1M1H", "P1H", "PT1D", "PT-5M", "PTXM"}) {
    EXPECT_FALSE(ParseIsoDuration(bad)) << bad;
  }
}

TEST(TimeFormatTest, FormatsAndRoundTrips) {
  EXPECT_EQ(FormatRfc3339(1797154518.0), "2026-12-13T09:35:18Z");
  EXPECT_EQ(FormatRfc3339(1797154518.25), "2026-12-13T09:35:18.250Z");
  EXPECT_EQ(FormatRfc3339(-1.0), "1969-12-31T23:59:59Z");
  for (double t = -1e9; t < 4e9; t += 12345678.9) {
    EXPECT_NEAR(*ParseRfc3339(FormatRfc3339(t)), t, 5e-4);
  }
}

}  // namespace
}  // namespace cleanmap
