#include "api/request_framer.h"

#include <gtest/gtest.h>

#include <string>

namespace cleanmap::api {
namespace {

using Status = RequestFramer::Status;

// Frames `bytes` as a connection would receive them, `step` bytes at a time, allowing bodies of
// up to `limit`; returns the final status.
Status FrameInSteps(RequestFramer& framer, const std::string& bytes, size_t step,
                    size_t limit = 1 << 20) {
  Status status = Status::kNeedMore;
  for (size_t have = std::min(step, bytes.size());; have = std::min(have + step, bytes.size())) {
    const std::string_view buffer(bytes.data(), have);
    status = framer.Advance(buffer);
    if (status == Status::kHeadReady) {
      framer.SetBodyLimit(limit);
      status = framer.Advance(buffer);
    }
    if (status != Status::kNeedMore || have == bytes.size()) return status;
  }
}

TEST(RequestFramerTest, FindsTheEndOfEachPipelinedRequestWhateverTheSegments) {
  const std::string first = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";
  const std::string second =
      "POST /api/v1/x?a=1 HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello";
  const std::string third =
      "PUT /y HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n3;ext=1\r\nabc\r\n2\r\nde\r\n0\r\n"
      "Trailer: t\r\n\r\n";
  for (size_t step : {size_t{1}, size_t{7}, size_t{4096}}) {
    std::string bytes = first + second + third;
    for (const std::string& expected : {first, second, third}) {
      RequestFramer framer;
      ASSERT_EQ(FrameInSteps(framer, bytes, step), Status::kComplete) << "step " << step;
      EXPECT_EQ(bytes.substr(0, framer.request_bytes()), expected) << "step " << step;
      bytes.erase(0, framer.request_bytes());
    }
    EXPECT_TRUE(bytes.empty());
  }
  RequestFramer framer;
  FrameInSteps(framer, second, 4096);
  EXPECT_EQ(framer.head().method, "POST");
  EXPECT_EQ(framer.head().path, "/api/v1/x");
  EXPECT_EQ(framer.head().query, "a=1");
  EXPECT_EQ(framer.head().content_length, 5u);
  EXPECT_EQ(framer.head().Header("content-length"), "5");
  EXPECT_TRUE(framer.head().keep_alive);
}

TEST(RequestFramerTest, ReportsTheHeadBeforeReadingTheBody) {
  RequestFramer framer;
  const std::string head =
      "POST /p HTTP/1.1\r\nContent-Length: 1000\r\nExpect: 100-continue\r\n\r\n";
  ASSERT_EQ(framer.Advance(head), Status::kHeadReady);
  EXPECT_TRUE(framer.head().expects_continue);
  EXPECT_TRUE(framer.head().has_body());
  framer.SetBodyLimit(999);
  EXPECT_EQ(framer.Advance(head), Status::kError);
  EXPECT_EQ(framer.error_status(), 413);
}

TEST(RequestFramerTest, ChunkedBodiesAreBoundedByPayloadAndByFraming) {
  RequestFramer over_limit;
  EXPECT_EQ(FrameInSteps(over_limit,
                         "POST /p HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n" +
                             std::string("10\r\n") + std::string(16, 'x') + "\r\n",
                         3, 15),
            Status::kError);
  EXPECT_EQ(over_limit.error_status(), 413);
  // A huge declared chunk is refused from its size line, before its data arrives.
  RequestFramer huge;
  EXPECT_EQ(FrameInSteps(huge, "POST /p HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nfffffff\r\n",
                         4096, 1 << 20),
            Status::kError);
  EXPECT_EQ(huge.error_status(), 413);
  // One-byte chunks cost six bytes each: framing is bounded too, not only the payload.
  std::string tiny = "POST /p HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 20000; ++i) tiny += "1\r\nx\r\n";
  RequestFramer framing;
  EXPECT_EQ(FrameInSteps(framing, tiny, 65536, 10000), Status::kError);
  EXPECT_EQ(framing.error_status(), 413);
}

struct Refusal {
  std::string request;
  int status;
};

TEST(RequestFramerTest, RefusesWhatCouldBeFramedTwoWays) {
  const std::string cl = "Content-Length: 3\r\n";
  const std::string te = "Transfer-Encoding: chunked\r\n";
  const std::vector<Refusal> cases = {
      {"POST /p HTTP/1.1\r\n" + cl + cl + "\r\nabc", 400},
      {"POST /p HTTP/1.1\r\n" + cl + te + "\r\n", 400},
      {"POST /p HTTP/1.1\r\nTransfer-Encoding: gzip, chunked\r\n\r\n", 400},
      {"POST /p HTTP/1.1\r\n" + te + te + "\r\n", 400},
      {"POST /p HTTP/1.1\r\nContent-Length: +3\r\n\r\nabc", 400},
      {"POST /p HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n", 400},
      {"GET /p HTTP/1.1\r\n" + te + "\r\n0\r\n\r\n", 400},
      {"GET /p HTTP/1.1\r\nX: a\r\n folded\r\n\r\n", 400},
      {"GET /p HTTP/1.1\r\nBad Name: a\r\n\r\n", 400},
      {"GET /p HTTP/1.1\r\nX: a\nY: b\r\n\r\n", 400},
      {"GET /p HTTP/1.1\r\nX: a\rb\r\n\r\n", 400},
      {"GET /index.html%00.png HTTP/1.1\r\n\r\n", 400},
      {"GET /a%zz HTTP/1.1\r\n\r\n", 400},
      {"GET http://elsewhere/ HTTP/1.1\r\n\r\n", 400},
      {"GET /p HTTP/2.0\r\n\r\n", 505},
      {"GET /p\r\n\r\n", 400},
      {"POST /p HTTP/1.1\r\n" + te + "\r\nzz\r\n", 400},
      {"POST /p HTTP/1.1\r\n" + te + "\r\n3\r\nabcX\r\n", 400},
  };
  for (const Refusal& refusal : cases) {
    RequestFramer framer;
    EXPECT_EQ(FrameInSteps(framer, refusal.request, 4096), Status::kError) << refusal.request;
    EXPECT_EQ(framer.error_status(), refusal.status) << refusal.request;
    EXPECT_FALSE(framer.error_detail().empty());
  }
}

TEST(RequestFramerTest, BoundsTheHeadBeforeItEnds) {
  FramerConfig config;
  config.max_head_bytes = 4096;
  config.max_headers = 10;
  RequestFramer endless(config);
  // A head that never ends is refused once it passes the bound, not when it ends.
  EXPECT_EQ(endless.Advance("GET / HTTP/1.1\r\nX: " + std::string(5000, 'a')), Status::kError);
  EXPECT_EQ(endless.error_status(), 431);
  std::string many = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 11; ++i) many += "X" + std::to_string(i) + ": v\r\n";
  RequestFramer counted(config);
  EXPECT_EQ(counted.Advance(many + "\r\n"), Status::kError);
  EXPECT_EQ(counted.error_status(), 431);
  RequestFramer long_target(config);
  EXPECT_EQ(long_target.Advance("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n"),
            Status::kError);
  EXPECT_EQ(long_target.error_status(), 431);  // the head bound comes first here
  FramerConfig wide;
  RequestFramer target(wide);
  EXPECT_EQ(target.Advance("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n"), Status::kError);
  EXPECT_EQ(target.error_status(), 414);
}

TEST(RequestFramerTest, KeepAliveFollowsTheVersionAndConnectionHeader) {
  const auto keep_alive = [](const std::string& request) {
    RequestFramer framer;
    EXPECT_EQ(FrameInSteps(framer, request, 4096), Status::kComplete) << request;
    return framer.head().keep_alive;
  };
  EXPECT_TRUE(keep_alive("GET / HTTP/1.1\r\n\r\n"));
  EXPECT_FALSE(keep_alive("GET / HTTP/1.1\r\nConnection: Close\r\n\r\n"));
  EXPECT_FALSE(keep_alive("GET / HTTP/1.1\r\nConnection: te, close\r\n\r\n"));
  EXPECT_FALSE(keep_alive("GET / HTTP/1.0\r\n\r\n"));
  EXPECT_TRUE(keep_alive("GET / HTTP/1.0\r\nConnection: keep-alive\r\n\r\n"));
  // Empty lines before a request are skipped; a POST without a length has an empty body.
  RequestFramer framer;
  EXPECT_EQ(FrameInSteps(framer, "\r\n\r\nPOST /p HTTP/1.1\r\n\r\nGET", 4096), Status::kComplete);
  EXPECT_EQ(framer.request_bytes(), std::string("\r\n\r\nPOST /p HTTP/1.1\r\n\r\n").size());
}

TEST(RequestFramerTest, DecodePathRefusesControlCharacters) {
  EXPECT_EQ(DecodePath("/a%20b/c+d"), "/a b/c+d");
  EXPECT_EQ(DecodePath("/%41%62"), "/Ab");
  EXPECT_FALSE(DecodePath("/x%00"));
  EXPECT_FALSE(DecodePath("/x%0a"));
  EXPECT_FALSE(DecodePath("/x%4"));
  EXPECT_FALSE(DecodePath("/x%"));
}

}  // namespace
}  // namespace cleanmap::api
