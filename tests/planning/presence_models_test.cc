// The temporal presence models on simulated weeks with known routines: a supermarket's crowd
// (quiet mornings, lunch and evening peaks, a busier Saturday) watched by a robot that either
// comes often (every slot seen several times) or rarely (two visits a day at random hours).
// Trajectories are the simulator's truth, so this measures the models, not the detectors.
#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <sstream>

#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "planning/cell_presence_layers.h"
#include "planning/planner.h"
#include "planning/schedule.h"
#include "server/cli.h"
#include "sim/crowd.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome
constexpr double kDay = 86400;
constexpr int kDays = 14;

void ImportMissions(mapstore::MapStore& store, const std::string& site,
                    const std::vector<sim::PersonTrack>& people, const std::vector<double>& starts,
                    double minutes, const sim::SiteLayout& layout) {
  int n = 0;
  for (const double t0 : starts) {
    const double t1 = t0 + 60 * minutes;
    maps::MissionData m;
    m.mission = {site + "-" + std::to_string(n++), site, "sim", t0, t1, true};
    for (double t = t0; t <= t1; t += 10)
      m.poses.push_back({t, layout.width / 2, layout.depth / 2, 0});
    for (const auto& p : people) {
      if (p.points.back().t < t0 || p.points.front().t > t1) continue;
      maps::Track track{std::to_string(p.id), {}};
      for (size_t k = 0; k < p.points.size(); k += 4) {
        const auto& q = p.points[k];
        if (q.t >= t0 && q.t <= t1) track.points.push_back({q.t, q.x, q.y});
      }
      if (track.points.size() >= 2) m.tracks.push_back(std::move(track));
    }
    store.ImportMission(m);
  }
}

// A site with four zones: strips across the layout, from the entrance side to the back.
void AddSite(mapstore::MapStore& store, const std::string& site, const sim::SiteLayout& layout,
             const std::vector<sim::PersonTrack>& people, const std::vector<double>& starts) {
  store.CreateSite({site, site, "Europe/Rome", 0.2, 60});
  for (int z = 0; z < 4; ++z) {
    const double x0 = layout.width * z / 4, x1 = layout.width * (z + 1) / 4;
    store.PutZone(site, {"strip" + std::to_string(z),
                         {{x0, 0}, {x1, 0}, {x1, layout.depth}, {x0, layout.depth}}});
  }
  ImportMissions(store, site, people, starts, 20, layout);
}

// Five missions a day at fixed local hours, Monday to Sunday of the first week.
std::vector<double> FixedHoursWeek(std::initializer_list<double> hours) {
  std::vector<double> starts;
  for (int d = 0; d < 7; ++d) {
    for (double h : hours) starts.push_back(kMonday + d * kDay + h * 3600);
  }
  return starts;
}

// Mean over zones of the static, histogram and FreMEn RMSE.
std::array<double, 3> MeanRmse(const std::vector<planning::ZonePresenceEvaluation>& e) {
  std::array<double, 3> r{0, 0, 0};
  for (const auto& z : e) {
    r[0] += z.scores.static_mean.rmse / static_cast<double>(e.size());
    r[1] += z.scores.histogram.rmse / static_cast<double>(e.size());
    r[2] += z.scores.fremen.rmse / static_cast<double>(e.size());
  }
  return r;
}

class PresenceModelsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("presence_models");
    mapstore::MapStoreConfig config;
    config.path = dir_->File("map.db");
    config.synchronous_full = false;
    config.human.footprint_radius_m = 40;  // the robot in the middle sees the whole shop
    mapstore::MapStore store(config);
    const sim::SiteLayout shop = sim::MakeSiteLayout("supermarket");
    // One day more than the missions cover: the truth for a planned day.
    people_ = new std::vector<sim::PersonTrack>(
        sim::SimulateCrowd(shop, kMonday, kMonday + (kDays + 1) * kDay, "Europe/Rome", {}, 21));
    const auto& people = *people_;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> hour(8.0, 21.0);
    std::vector<double> often, rarely;
    for (int d = 0; d < kDays; ++d) {
      for (int h = 8; h <= 20; h += 2) often.push_back(kMonday + d * kDay + h * 3600 + 1200);
      for (int k = 0; k < 2; ++k) rarely.push_back(kMonday + d * kDay + hour(rng) * 3600);
    }
    AddSite(store, "often", shop, people, often);
    AddSite(store, "rarely", shop, people, rarely);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete people_;
  }

  static std::vector<planning::ZonePresenceEvaluation> Evaluate(const std::string& site) {
    mapstore::MapStoreConfig config;
    config.path = dir_->File("map.db");
    mapstore::MapStore store(config);
    return planning::EvaluatePresenceModels(
        planning::BuildSiteModel(store, site, planning::ZoneSamples::kIncluded),
        kMonday + 10 * kDay);
  }
  static testing::TempDir* dir_;
  static std::vector<sim::PersonTrack>* people_;
};
testing::TempDir* PresenceModelsTest::dir_ = nullptr;
std::vector<sim::PersonTrack>* PresenceModelsTest::people_ = nullptr;

TEST_F(PresenceModelsTest, WithManyVisitsHistogramAndFremenBeatTheStaticModel) {
  const auto e = Evaluate("often");
  ASSERT_EQ(e.size(), 4u);
  const auto r = MeanRmse(e);
  std::cout << "often (7 missions a day): RMSE static " << r[0] << " histogram " << r[1]
            << " FreMEn " << r[2] << " (people per zone, 4 held-out days)\n";
  EXPECT_GT(e[0].scores.test_samples, 20u);
  EXPECT_LT(r[1], 0.9 * r[0]);
  EXPECT_LT(r[2], 0.9 * r[0]);
}

TEST_F(PresenceModelsTest, WithFewVisitsFremenBeatsTheHistogram) {
  const auto e = Evaluate("rarely");
  ASSERT_EQ(e.size(), 4u);
  const auto r = MeanRmse(e);
  std::cout << "rarely (2 missions a day at random hours): RMSE static " << r[0] << " histogram "
            << r[1] << " FreMEn " << r[2] << "\n";
  EXPECT_LT(r[2], r[1]);
  EXPECT_LT(r[2], r[0]);
}

TEST_F(PresenceModelsTest, ScheduleAvoidsTheBusyHoursOfTheNextDay) {
  mapstore::MapStoreConfig config;
  config.path = dir_->File("map.db");
  mapstore::MapStore store(config);
  const auto model = planning::BuildSiteModel(store, "often");
  planning::CleaningRules rules;  // the shop is open 8-21: the robot cleans while it is open
  for (auto& day : rules.hours) day = {{8 * 3600.0, 21 * 3600.0}};
  planning::ScheduleRequest q;
  q.date = *maps::ParseLocalDate("2026-12-21");  // the day after the last mission
  q.duration_s = 1800;
  const auto plan = planning::PlanDay(model, rules, q);
  ASSERT_EQ(plan.windows.size(), 4u);
  // The truth of that day: people in each zone, minute by minute, from the simulator.
  const sim::SiteLayout shop = sim::MakeSiteLayout("supermarket");
  auto true_people = [&](const std::string& zone, double t0, double t1) {
    const int z = zone.back() - '0';
    const double x0 = shop.width * z / 4, x1 = shop.width * (z + 1) / 4;
    double sum = 0;
    int n = 0;
    for (double t = t0; t < t1; t += 60, ++n) {
      for (const auto& p : sim::WorldAt(shop, *people_, t).people) sum += p.x >= x0 && p.x < x1;
    }
    return sum / n;
  };
  double ratio = 0;
  for (const auto& w : plan.windows) {
    const double in_window = true_people(w.zone, w.window.start, w.window.end);
    const double all_day = true_people(w.zone, plan.allowed[0].first, plan.allowed[0].second);
    std::cout << w.zone << " " << FormatRfc3339(w.window.start) << ": truly " << in_window
              << " people vs " << all_day << " on average while open (predicted "
              << w.window.expected_people << ", " << ToString(w.window.model) << ")\n";
    EXPECT_LT(in_window, all_day) << w.zone;
    ratio += in_window / all_day / 4;
  }
  // Four half-hours for one robot: two in the quiet morning, two in the afternoon lull (measured
  // 60 % of the zones' mean while open); lunch and evening peaks are avoided.
  EXPECT_LT(ratio, 0.7);
  for (size_t k = 1; k < plan.windows.size(); ++k) {
    EXPECT_LE(plan.windows[k - 1].window.end, plan.windows[k].window.start);
  }
}

// Per cell, on the same held-out days: each (mission, slot, cell) is a sample of the people in
// a 0.2 m cell.
TEST_F(PresenceModelsTest, CellHistogramSharedAcrossDaysBeatsFremenAndTheStaticModel) {
  mapstore::MapStoreConfig config;
  config.path = dir_->File("map.db");
  mapstore::MapStore store(config);
  for (const char* site : {"often", "rarely"}) {
    const auto e = planning::CellPresenceLayers(store).Evaluate(site, kMonday + 10 * kDay);
    std::cout << site << " cells: " << e.scored_cells << " samples, RMSE static "
              << e.static_mean.rmse << " histogram " << e.histogram.rmse << " fremen "
              << e.fremen.rmse << " best " << e.best.rmse << " (FreMEn chosen for "
              << 100 * e.fremen_chosen_share << " %, mean order " << e.mean_order << ")\n";
    ASSERT_GT(e.scored_cells, 10000u);
    EXPECT_LE(e.best.rmse, e.histogram.rmse) << site;
    if (std::string(site) == "often") {
      EXPECT_LT(e.fremen.rmse, e.static_mean.rmse);
      EXPECT_LT(e.histogram.rmse, e.static_mean.rmse);
    } else {
      // Two random looks a day: a cell's seconds are mostly chance and little beats the cell's
      // mean (measured 0.978x static for the histogram, 0.983x for FreMEn; 1.004x and 1.033x
      // while people walked through one another, and stood in the middle of the aisle).
      EXPECT_LT(e.histogram.rmse, 1.02 * e.static_mean.rmse);
    }
    // A cell's slot mean is a few passers-by even after 40 minutes of looking; drawn towards the
    // same hour of the other days it predicts better than the cell's rhythm over the week
    // (measured 0.904x static against FreMEn's 0.934x with 14 looks per slot, 0.978x against
    // 0.983x with 2 random looks a day; 0.974x against 0.990x and 1.004x against 1.033x before
    // people kept clear of one another). It was the other way round with plain slot means.
    EXPECT_LT(e.histogram.rmse, e.fremen.rmse) << site;
  }
}

// The case: a robot that has come at the same five hours Monday to Thursday predicts
// Friday to Sunday. Slots of those days were never seen, so the models must share structure
// across days: the histogram takes the same hours of the other days, FreMEn keeps to the day's
// harmonics. Saturday is busier and Sunday shuts at 13:00, which nothing seen Monday to
// Thursday shows: that is what is left of the error.
// Zone RMSE (mean over zones) of the static mean, the histogram and FreMEn on [from, to) when
// trained on what came before `trained_until`.
std::array<double, 3> DayRmse(const planning::SiteModel& model, double trained_until, double from,
                              double to) {
  std::array<double, 3> d{0, 0, 0};
  for (const auto& z : model.zones) {
    std::vector<planning::PresenceSample> train, test;
    for (const auto& s : z.samples) {
      if (s.t < trained_until) train.push_back(s);
      if (s.t >= from && s.t < to) test.push_back(s);
    }
    const auto scores =
        planning::ScorePresenceModels(train, test, model.slots, {}, model.open_slots);
    d[0] += scores.static_mean.rmse, d[1] += scores.histogram.rmse, d[2] += scores.fremen.rmse;
  }
  return d;
}

struct HeldOutDays {
  std::array<double, 3> zones;  // mean zone RMSE: static, histogram, FreMEn
  planning::CellPresenceEvaluation cells;
  std::array<std::array<double, 3>, 3> days;  // Friday, Saturday, Sunday
};

// Trained Monday to Thursday, scored Friday to Sunday; printed.
HeldOutDays ScoreHeldOutDays(mapstore::MapStore& store, const std::string& site,
                             const std::string& label) {
  const double thursday_end = kMonday + 4 * kDay;
  const auto model = planning::BuildSiteModel(store, site, planning::ZoneSamples::kIncluded);
  const auto e = planning::EvaluatePresenceModels(model, thursday_end);
  EXPECT_EQ(e.size(), 4u) << site;
  HeldOutDays h{MeanRmse(e), planning::CellPresenceLayers(store).Evaluate(site, thursday_end), {}};
  const auto& r = h.zones;
  const auto& c = h.cells;
  std::cout << site << " " << label
            << " (5 missions a day, Mon-Thu -> Fri-Sun): zone RMSE histogram " << r[1] / r[0]
            << "x static, FreMEn " << r[2] / r[0] << "x (static " << r[0]
            << " people); cells: histogram " << c.histogram.rmse / c.static_mean.rmse
            << "x static, FreMEn " << c.fremen.rmse / c.static_mean.rmse << "x, best "
            << c.best.rmse / c.static_mean.rmse << "x (" << c.scored_cells << " samples)\n";
  for (int day = 4; day < 7; ++day) {
    const auto d = DayRmse(model, thursday_end, kMonday + day * kDay, kMonday + (day + 1) * kDay);
    h.days[static_cast<size_t>(day - 4)] = d;
    std::cout << "  day " << day << ": zone histogram " << d[1] / d[0] << "x static, FreMEn "
              << d[2] / d[0] << "x\n";
  }
  return h;
}

TEST_F(PresenceModelsTest, FixedHoursMondayToThursdayPredictFridayToSunday) {
  mapstore::MapStoreConfig config;  // its own store: only this test needs these weeks
  config.path = dir_->File("weeks.db");
  config.synchronous_full = false;
  config.human.footprint_radius_m = 40;
  mapstore::MapStore store(config);
  AddSite(store, "fixed", sim::MakeSiteLayout("supermarket"), *people_,
          FixedHoursWeek({8.5, 10.5, 12.5, 15.5, 18.5}));
  // Kept aside for scoring: crowds of other seeds, other hours, and an airport.
  for (const char* kind : {"supermarket", "airport"}) {
    const sim::SiteLayout layout = sim::MakeSiteLayout(kind);
    const auto crowd = sim::SimulateCrowd(layout, kMonday, kMonday + 7 * kDay, "Europe/Rome", {},
                                          std::string(kind) == "airport" ? 78 : 77);
    AddSite(store, std::string("scoring-") + kind, layout, crowd,
            FixedHoursWeek({9.0, 11.5, 14.0, 16.5, 19.5}));
  }
  for (const char* site : {"fixed", "scoring-supermarket", "scoring-airport"}) {
    const HeldOutDays plain = ScoreHeldOutDays(store, site, "without opening hours");
    // Friday is a weekday like those seen: the same hours of Monday to Thursday predict it.
    EXPECT_LT(plain.days[0][1], 0.75 * plain.days[0][0]) << site;
    EXPECT_LT(plain.zones[1], plain.zones[0]) << site;
    EXPECT_LT(plain.zones[2], plain.zones[0]) << site;
    if (std::string(site) == "fixed") {  // the week tuned on (scoring weeks: see the note)
      EXPECT_LT(plain.zones[1], 0.75 * plain.zones[0]);
      EXPECT_LT(plain.cells.best.rmse, plain.cells.static_mean.rmse);
    }
    // The manager tells the site's opening hours: the supermarket shuts at 13:00 on Sunday,
    // which no weekday shows.
    maps::Site with_hours = store.GetSite(site);
    with_hours.opening_hours =
        sim::MakeSiteLayout(std::string(site) == "scoring-airport" ? "airport" : "supermarket")
            .opening_hours;
    store.UpdateSite(with_hours);
    const HeldOutDays known = ScoreHeldOutDays(store, site, "with opening hours");
    if (std::string(site) == "scoring-airport") {
      // Open 05-23 every day: every mission was in opening hours, so nothing changes. What is
      // left is that Friday to Sunday is busier, which no Monday to Thursday shows.
      EXPECT_DOUBLE_EQ(known.zones[1], plain.zones[1]);
    } else {  // measured 0.45x and 0.45x (cells 0.86x and 0.89x)
      EXPECT_LT(known.zones[1], 0.7 * known.zones[0]) << site;
      EXPECT_LT(known.zones[2], 0.7 * known.zones[0]) << site;
      EXPECT_LT(known.cells.best.rmse, known.cells.static_mean.rmse) << site;
      EXPECT_LT(known.days[2][1], 0.2 * known.days[2][0]) << site;  // Sunday afternoons shut
    }
    // The static mean is the same plain mean with or without them: the reference stays put.
    EXPECT_DOUBLE_EQ(known.zones[0], plain.zones[0]) << site;
    EXPECT_DOUBLE_EQ(known.cells.static_mean.rmse, plain.cells.static_mean.rmse) << site;
  }
}

TEST_F(PresenceModelsTest, EvalPresencePrintsEveryZoneAndTheBestModel) {
  std::ostringstream out, err;
  ASSERT_EQ(server::RunCli({"eval-presence", "--db", dir_->File("map.db"), "--site", "rarely",
                            "--holdout-days", "4"},
                           out, err),
            0)
      << err.str();
  EXPECT_NE(out.str().find("\"zone\":\"strip3\""), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("\"best\":\"fremen\""), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("{\"cells\":{"), std::string::npos) << out.str();
  std::ostringstream none_out, none_err;
  EXPECT_EQ(server::RunCli({"eval-presence", "--db", dir_->File("map.db"), "--site", "nowhere"},
                           none_out, none_err),
            3);
}

}  // namespace
}  // namespace cleanmap
