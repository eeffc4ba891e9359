#include "api/access_log.h"

#include <gtest/gtest.h>

#include <sstream>

namespace cleanmap::api {
namespace {

constexpr double kNoon = 1796644800.25;  // 2026-12-07T12:00:00.250Z

TEST(AccessLogTest, ALineIsLogfmtWithTheRouteAndTheTokensName) {
  const AccessLogEntry entry{"POST", "/api/v1/missions/{mission}/end", 200, 164, 0.00183, "robot-1",
                             ""};
  EXPECT_EQ(FormatAccessLine(kNoon, entry),
            "ts=2026-12-07T12:00:00.250Z method=POST route=/api/v1/missions/{mission}/end "
            "status=200 bytes=164 us=1830 token=robot-1");
}

TEST(AccessLogTest, AServerErrorCarriesItsCauseAndOddValuesAreQuoted) {
  const AccessLogEntry entry{"GET", "unmatched", 503, 90, 0.5, "", "disk \"full\"\n=\x01"};
  EXPECT_EQ(FormatAccessLine(kNoon, entry),
            "ts=2026-12-07T12:00:00.250Z method=GET route=unmatched status=503 bytes=90 "
            "us=500000 token=- cause=\"disk \\\"full\\\"\\x0a=\\x01\"");
}

TEST(AccessLogTest, RecordWritesOneLinePerRequest) {
  std::ostringstream out;
  AccessLog log(out, std::make_shared<FakeClock>(kNoon));
  log.Record({"GET", "/healthz", 200, 15, 0.0001, "", ""});
  log.Record({"GET", "web", 304, 0, 0.0002, "", ""});
  EXPECT_EQ(out.str(),
            "ts=2026-12-07T12:00:00.250Z method=GET route=/healthz status=200 bytes=15 us=100 "
            "token=-\n"
            "ts=2026-12-07T12:00:00.250Z method=GET route=web status=304 bytes=0 us=200 token=-\n");
}

}  // namespace
}  // namespace cleanmap::api
