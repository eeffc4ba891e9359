#include "api/site_locale.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/errors.h"
#include "common/time_format.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

double At(const char* rfc3339) { return ParseRfc3339(rfc3339).value(); }

TEST(SiteLocaleTest, RomeReadsItsOwnClockWithWinterAndSummerOffsets) {
  EXPECT_EQ(FormatLocalRfc3339("Europe/Rome", At("2026-12-07T09:05:00Z")),
            "2026-12-07T10:05:00+01:00");
  EXPECT_EQ(FormatLocalMinutes("Europe/Rome", At("2026-12-07T09:05:00Z")),
            "2026-12-07 10:05 +01:00");
  EXPECT_EQ(FormatLocalRfc3339("Europe/Rome", At("2026-07-06T08:05:00Z")),
            "2026-07-06T10:05:00+02:00");
  EXPECT_EQ(FormatLocalClock("Europe/Rome", At("2026-07-06T08:05:00Z")), "10:05 +02:00");
  // Late evening UTC is already the next day in Rome.
  EXPECT_EQ(FormatLocalMinutes("Europe/Rome", At("2026-12-07T23:30:00Z")),
            "2026-12-08 00:30 +01:00");
  EXPECT_EQ(FormatLocalDay("Europe/Rome", At("2026-12-07T23:30:00Z")), "2026-12-08");
}

TEST(SiteLocaleTest, NewYorkIsBehindUtcAndSpringsForwardOnItsOwnDate) {
  EXPECT_EQ(FormatLocalRfc3339("America/New_York", At("2026-12-07T15:05:00Z")),
            "2026-12-07T10:05:00-05:00");
  EXPECT_EQ(FormatLocalMinutes("America/New_York", At("2026-07-06T14:05:00Z")),
            "2026-07-06 10:05 -04:00");
  // 2026-03-08: the clocks go from 01:59:59 EST straight to 03:00:00 EDT (Europe waits until
  // the 29th).
  EXPECT_EQ(FormatLocalRfc3339("America/New_York", At("2026-03-08T06:59:59Z")),
            "2026-03-08T01:59:59-05:00");
  EXPECT_EQ(FormatLocalRfc3339("America/New_York", At("2026-03-08T07:00:00Z")),
            "2026-03-08T03:00:00-04:00");
  EXPECT_EQ(FormatLocalRfc3339("Europe/Rome", At("2026-03-08T07:00:00Z")),
            "2026-03-08T08:00:00+01:00");
  // Evening in New York is already tomorrow in UTC.
  EXPECT_EQ(FormatLocalDay("America/New_York", At("2026-12-08T03:00:00Z")), "2026-12-07");
}

TEST(SiteLocaleTest, LocalTextNamesTheSameInstant) {
  for (const char* zone : {"Europe/Rome", "America/New_York", "Asia/Kolkata", "UTC"}) {
    for (double t : {At("2026-12-07T09:05:00Z") + 0.25, At("2026-03-29T01:00:00Z"),
                     At("2026-11-01T06:30:00Z")}) {
      EXPECT_EQ(ParseRfc3339(FormatLocalRfc3339(zone, t)), t) << zone << " " << t;
    }
  }
  EXPECT_EQ(FormatLocalRfc3339("Asia/Kolkata", At("2026-12-07T09:05:00Z")),
            "2026-12-07T14:35:00+05:30");
  EXPECT_EQ(FormatLocalRfc3339("UTC", At("2026-12-07T09:05:00Z") + 0.25),
            "2026-12-07T09:05:00.250+00:00");
  // Minutes are cut, not rounded: 10:05:59 started at 10:05.
  EXPECT_EQ(FormatLocalMinutes("Europe/Rome", At("2026-12-07T09:05:59Z") + 0.9),
            "2026-12-07 10:05 +01:00");
  EXPECT_THROW(FormatLocalRfc3339("Mars/Olympus_Mons", 0), InvalidInput);
}

TEST(SiteLocaleTest, CountriesComeFromZoneTabFollowingLinks) {
  EXPECT_EQ(ZoneCountry("Europe/Rome"), "IT");
  EXPECT_EQ(ZoneCountry("America/New_York"), "US");
  EXPECT_EQ(ZoneCountry("US/Eastern"), "US");        // a link, not in zone.tab
  EXPECT_EQ(ZoneCountry("America/Anguilla"), "AI");  // listed, though a link to Puerto Rico
  EXPECT_EQ(ZoneCountry("America/Montreal"), "CA");  // a link to Toronto
  EXPECT_EQ(ZoneCountry("UTC"), "");
  EXPECT_EQ(ZoneCountry("Etc/GMT+5"), "");
}

TEST(SiteLocaleTest, LetterInNorthAmericaAndThePhilippinesA4Elsewhere) {
  for (const char* zone :
       {"America/New_York", "America/Los_Angeles", "Pacific/Honolulu", "US/Pacific",
        "America/Toronto", "America/Mexico_City", "Asia/Manila", "America/Puerto_Rico"}) {
    EXPECT_EQ(PaperSizeFor(zone), PaperSize::kLetter) << zone;
  }
  for (const char* zone : {"Europe/Rome", "Europe/London", "America/Sao_Paulo", "Asia/Tokyo",
                           "Australia/Sydney", "Africa/Lagos", "UTC", "America/Anguilla"}) {
    EXPECT_EQ(PaperSizeFor(zone), PaperSize::kA4) << zone;
  }
  EXPECT_STREQ(CssPageSize(PaperSize::kA4), "A4");
  EXPECT_STREQ(CssPageSize(PaperSize::kLetter), "letter");
}

TEST(SiteLocaleTest, AnotherTzFolderIsReadAndAMissingOneMeansA4) {
  testing::TempDir dir("site_locale_test");
  std::ofstream(dir.File("zone.tab")) << "# a comment\n"
                                      << "US\t+4042-07400\tTest/Gotham\tcomic\n"
                                      << "IT\t+4154+01229\tTest/Roma\n";
  EXPECT_EQ(ZoneCountry("Test/Gotham", dir.path().string()), "US");
  EXPECT_EQ(PaperSizeFor("Test/Gotham", dir.path().string()), PaperSize::kLetter);
  EXPECT_EQ(PaperSizeFor("Test/Roma", dir.path().string()), PaperSize::kA4);
  EXPECT_EQ(PaperSizeFor("America/New_York", dir.File("nowhere")), PaperSize::kA4);
}

}  // namespace
}  // namespace cleanmap::api
