#include "api/json_body.h"

#include <gtest/gtest.h>

#include "common/errors.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

// A dirt observation's pixel count is optional (one vote when absent) and bounded: a whole
// number 1..2^24, anything else a 4xx naming the field.
TEST(JsonBodyTest, DirtSamplesAreOptionalAndBounded) {
  const auto dirt = ParseDirt(json::parse(R"([{"t": 1e9, "x": 1, "y": 2, "score": 3, "dirty": true},
      {"t": 1e9, "x": 1, "y": 2.2, "score": 3, "dirty": false, "samples": 640}])"));
  ASSERT_EQ(dirt.size(), 2u);
  EXPECT_EQ(dirt[0].samples, 1);
  EXPECT_EQ(dirt[1].samples, 640);
  for (const char* bad : {"0", "-4", "1.5", "\"12\"", "16777217", "1e30", "null"}) {
    const json body = json::parse(std::string(R"([{"t": 1e9, "x": 1, "y": 2, "score": 3, )") +
                                  R"("dirty": true, "samples": )" + bad + "}]");
    try {
      ParseDirt(body);
      ADD_FAILURE() << "samples " << bad << " was accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("/0/samples"), std::string::npos) << e.what();
    }
  }
}

// Found by the probe: 2^64 - 1 read as int64 was -1, and merged with track -1.
TEST(JsonBodyTest, TrackIdsKeepTheirValueWhateverTheirSize) {
  const auto tracks = ParseTracks(json::parse(R"([
      {"track_id": 18446744073709551615, "points": [{"t": 1e9, "x": 1, "y": 2}]},
      {"track_id": -1, "points": [{"t": 1e9, "x": 3, "y": 4}]},
      {"track_id": "walker", "points": []}])"));
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[0].id, "18446744073709551615");
  EXPECT_EQ(tracks[1].id, "-1");
  EXPECT_EQ(tracks[2].id, "walker");
}

}  // namespace
}  // namespace cleanmap::api
