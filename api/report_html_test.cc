#include "api/report_html.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>

#include "api/heatmap_png.h"
#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "planning/mission_report.h"
#include "tests/testing/markup_scan.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

double At(const char* rfc3339) { return ParseRfc3339(rfc3339).value(); }

// A robot driving along y = 0 from x = 0 to x = 60 at 1 m/s.
maps::MissionData Drive(const std::string& id, const std::string& site, double t0) {
  maps::MissionData m;
  m.mission = {id, site, "flobot-1", t0, t0 + 60, true};
  for (int k = 0; k <= 60; ++k) m.poses.push_back({t0 + k, static_cast<double>(k), 0.0, 0.0});
  return m;
}

// Walls round a 70 m x 20 m hall, the floor inside free.
maps::StaticMap Hall() {
  maps::StaticMap map;
  map.cell_size = 0.2;
  map.i0 = -25;
  map.j0 = -50;
  map.width = 350;
  map.height = 100;
  map.cells.assign(350 * 100, 0);
  for (int32_t j = 0; j < map.height; ++j) {
    for (int32_t i = 0; i < map.width; ++i) {
      if (i == 0 || j == 0 || i == map.width - 1 || j == map.height - 1) {
        map.cells[static_cast<size_t>(j) * map.width + i] = 100;
      }
    }
  }
  return map;
}

std::map<std::string, std::pair<double, double>> Labels(const std::string& html,
                                                        const std::string& cls) {
  return testing::TextLabels(html, cls);
}

// The text between `<h2>title</h2>` and the next heading.
std::string Section(const std::string& html, const std::string& title) {
  const size_t begin = html.find("<h2>" + title);
  if (begin == std::string::npos) return "";
  return html.substr(begin, html.find("<h2>", begin + 4) - begin);
}

class ReportHtmlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = testing::ScratchStore(dir_);
    store_->CreateSite({"rome", "Via Roma & Co", "Europe/Rome", 0.2, 60});
    store_->CreateSite({"ny", "Fifth Avenue", "America/New_York", 0.2, 60});
    store_->PutZone("rome", {"entrance", {{0, -2}, {10, -2}, {10, 2}, {0, 2}}});
    store_->PutStaticMap("rome", Hall());
  }

  std::string Html(const std::string& mission) {
    return MissionReportHtml(*store_, planning::BuildMissionReport(*store_, mission));
  }

  // A Rome mission with two dirt spots (two cells in the entrance, one beyond it), a floor
  // object and a person standing 3 m beside the path.
  void ImportRomeMission(double t0) {
    maps::MissionData m = Drive("rome-1", "rome", t0);
    for (double x : {5.1, 5.3, 20.1}) m.dirt.push_back({t0 + x, x, 0.1, 20, true});
    m.dirt.push_back({t0 + 30, 30.1, 0.1, 1, false});
    m.floor_objects.push_back({t0 + 40, 40.0, 0.5, 0.3, 0.2, 0.1});
    maps::Track person{"p", {}};
    for (int k = 10; k <= 30; ++k) person.points.push_back({t0 + k, 20.0, 3.0});
    m.tracks.push_back(person);
    store_->ImportMission(m);
  }

  testing::TempDir dir_{"report_html_test"};
  std::unique_ptr<mapstore::MapStore> store_;
};

TEST_F(ReportHtmlTest, RomeReadsLocalTimeWithItsOffsetOnA4) {
  ImportRomeMission(At("2026-12-07T09:05:00Z"));
  const std::string html = Html("rome-1");
  EXPECT_NE(html.find("<th>start</th><td>2026-12-07 10:05 +01:00</td>"), std::string::npos);
  EXPECT_NE(html.find("<th>end</th><td>2026-12-07 10:06 +01:00</td>"), std::string::npos);
  EXPECT_NE(html.find("Monday 2026-12-07"), std::string::npos);
  EXPECT_NE(html.find("(Europe/Rome)"), std::string::npos);
  EXPECT_EQ(html.find("T09:05:00Z"), std::string::npos);  // no UTC left on the page
  EXPECT_EQ(html.find("09:05"), std::string::npos);
  EXPECT_NE(html.find("@page{size:A4;"), std::string::npos);
  EXPECT_EQ(html.find("size:letter"), std::string::npos);
  // The floor object was first seen at 10:05:40 local.
  EXPECT_NE(Section(html, "Floor objects met").find("<td>10:05 +01:00</td>"), std::string::npos);
  EXPECT_NE(html.find("Via Roma &amp; Co: cleaning report"), std::string::npos);
}

TEST_F(ReportHtmlTest, NewYorkReadsEasternTimeSummerAndWinterOnLetter) {
  store_->ImportMission(Drive("ny-summer", "ny", At("2026-07-06T14:05:00Z")));
  store_->ImportMission(Drive("ny-winter", "ny", At("2026-12-07T15:05:00Z")));
  const std::string summer = Html("ny-summer"), winter = Html("ny-winter");
  EXPECT_NE(summer.find("<td>2026-07-06 10:05 -04:00</td>"), std::string::npos);
  EXPECT_NE(winter.find("<td>2026-12-07 10:05 -05:00</td>"), std::string::npos);
  EXPECT_NE(summer.find("@page{size:letter;"), std::string::npos);
  EXPECT_EQ(summer.find("size:A4"), std::string::npos);
  EXPECT_NE(summer.find("(America/New_York)"), std::string::npos);
}

TEST_F(ReportHtmlTest, EmptyTablesSayNone) {
  store_->ImportMission(Drive("ny-winter", "ny", At("2026-12-07T15:05:00Z")));
  const std::string html = Html("ny-winter");
  for (const char* title : {"Zones", "Dirt spots", "Floor objects met"}) {
    const std::string section = Section(html, title);
    EXPECT_NE(section.find("<p class=\"none\">none"), std::string::npos) << title << section;
    EXPECT_EQ(section.find("<table"), std::string::npos) << title;
  }
  EXPECT_NE(html.find("<th>dirt found</th><td>none</td>"), std::string::npos);
  EXPECT_NE(html.find("<th>people met</th><td>none within 10 m</td>"), std::string::npos);
  EXPECT_EQ(html.find("class=\"spot\""), std::string::npos);
}

TEST_F(ReportHtmlTest, DirtSpotsAreNumberedOnTheMapWhereTheTableSays) {
  ImportRomeMission(At("2026-12-07T09:05:00Z"));
  const auto report = planning::BuildMissionReport(*store_, "rome-1");
  ASSERT_EQ(report.dirt_spots.size(), 2u);
  const std::string html = MissionReportHtml(*store_, report);
  // The table: spot 1 (two cells) in the entrance, spot 2 outside every zone.
  const std::string table = Section(html, "Dirt spots");
  EXPECT_NE(table.find("<tr><td class=\"n\">1</td><td>entrance</td><td class=\"n\">5.2</td>"
                       "<td class=\"n\">0.1</td><td class=\"n\">0.08</td></tr>"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("<tr><td class=\"n\">2</td><td>-</td><td class=\"n\">20.1</td>"),
            std::string::npos);
  // The map: each number once, its dot where the axes put the spot's x and y.
  const auto x = Labels(html, "tick-x"), y = Labels(html, "tick-y");
  ASSERT_TRUE(x.count("0") && x.count("10") && y.count("0") && y.count("5")) << html.size();
  const double kx = (x.at("10").first - x.at("0").first) / 10;
  const double ky = (y.at("0").second - y.at("5").second) / 5;
  int markers = 0;
  for (const auto& [number, marker] : testing::SpotMarkers(html)) {
    ++markers;
    ASSERT_GE(number, 1);
    ASSERT_LE(number, 2);
    EXPECT_EQ(marker.label, std::to_string(number));  // the label shows its own number
    const auto& spot = report.dirt_spots[static_cast<size_t>(number - 1)];
    EXPECT_NEAR(marker.x, x.at("0").first + spot.x * kx, 0.2) << number;
    EXPECT_NEAR(marker.y, y.at("0").second - spot.y * ky, 0.2) << number;
  }
  EXPECT_EQ(markers, 2);
  EXPECT_NE(html.find("class=\"scale-bar\""), std::string::npos);
  EXPECT_NE(html.find(">entrance</text>"), std::string::npos);  // the zone named on the map
}

TEST_F(ReportHtmlTest, ThePeopleMapHasANumericLegend) {
  ImportRomeMission(At("2026-12-07T09:05:00Z"));
  const std::string html = Html("rome-1");
  const std::string people = Section(html, "People during the mission");
  const auto text_of = [&people](const std::string& cls) {
    const auto e = testing::Elements(people, "<span class=\"" + cls + "\"");
    return e.empty() ? std::string("(missing)") : e.front().text;
  };
  const auto bar = testing::Elements(people, "<span class=\"bar\"");
  ASSERT_FALSE(bar.empty()) << people.substr(0, 600);
  const std::string style = testing::Attribute(bar.front().tag, "style");
  EXPECT_EQ(style.rfind("background:linear-gradient(90deg,#", 0), 0u) << style;
  EXPECT_EQ(std::count(style.begin(), style.end(), '#'), 9) << style;  // nine stops
  EXPECT_EQ(text_of("min"), "0");
  std::string max = text_of("max");
  if (max.rfind("&ge; ", 0) == 0) max = max.substr(5);
  const ValueRange range =
      DefaultValueRange(store_->ReadMissionLayer("rome-1", maps::StoredLayer::kPersonSeconds));
  ASSERT_GT(range.max, 1);
  EXPECT_NEAR(std::stod(max), range.max, 0.05 * range.max);
  EXPECT_EQ(text_of("unit"), "person-seconds per 0.20 m &times; 0.20 m cell");
  EXPECT_NE(people.find("<svg class=\"map\""), std::string::npos);
}

TEST_F(ReportHtmlTest, TheNightlyIndexListsLocalTimesOrSaysNone) {
  ImportRomeMission(At("2026-12-07T09:05:00Z"));
  const maps::Site rome = store_->GetSite("rome");
  const std::string empty = ReportIndexHtml(rome, "2026-12-08", {});
  EXPECT_NE(empty.find("<p class=\"none\">none"), std::string::npos);
  EXPECT_EQ(empty.find("<table"), std::string::npos);
  EXPECT_NE(empty.find("@page{size:A4;"), std::string::npos);
  ReportIndexEntry entry = IndexEntryOf(planning::BuildMissionReport(*store_, "rome-1"));
  entry.mission = "rome 1/<b>";
  const std::string index = ReportIndexHtml(rome, "2026-12-07", {entry});
  EXPECT_NE(index.find("<td>2026-12-07 10:05 +01:00</td><td>2026-12-07 10:06 +01:00</td>"),
            std::string::npos);
  EXPECT_NE(index.find("<a href=\"rome%201%2F%3Cb%3E.html\">rome 1/&lt;b&gt;</a>"),
            std::string::npos);
  EXPECT_NE(index.find("<h1>Via Roma &amp; Co, 2026-12-07</h1>"), std::string::npos);
  EXPECT_NE(ReportIndexHtml(store_->GetSite("ny"), "2026-12-07", {}).find("size:letter"),
            std::string::npos);
}

}  // namespace
}  // namespace cleanmap::api
