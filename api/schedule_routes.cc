// A robot's cleaning plan as JSON or iCalendar, and calendar feeds: an operator makes a feed of a
// site, whose secret URL a calendar application subscribes to (calendar clients cannot send a
// bearer header), and revokes it when it leaks or is no longer wanted. A feed is a token of role
// `feed`, scoped to its site, that no other route accepts; its URL is its only credential.
#include <algorithm>
#include <charconv>
#include <sstream>

#include "api/auth.h"
#include "api/icalendar.h"
#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "planning/schedule.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

constexpr int kMaxFeedDays = 31;

// ?zones=a,b,c. Zone names cannot hold commas (refused when a zone is made), so a comma always
// separates two names.
std::vector<std::string> QueryZones(const ApiRequest& r) {
  std::vector<std::string> zones;
  if (const auto list = r.Query("zones")) {
    std::stringstream names(*list);
    for (std::string name; std::getline(names, name, ',');) {
      if (!name.empty()) zones.push_back(name);
    }
    if (zones.size() > 100) throw InvalidInput("?zones= may name at most 100 zones");
  }
  return zones;
}

int QueryDays(const ApiRequest& r, int fallback) {
  const auto text = r.Query("days");
  if (!text) return fallback;
  int days = 0;
  const auto [p, ec] = std::from_chars(text->data(), text->data() + text->size(), days);
  if (ec != std::errc() || p != text->data() + text->size() || days < 1 || days > kMaxFeedDays) {
    throw InvalidInput("?days= must be a whole number of days from 1 to " +
                       std::to_string(kMaxFeedDays));
  }
  return days;
}

// The zones, window length and spacing the request asks for (q.date is set per day).
planning::ScheduleRequest QuerySchedule(const ApiRequest& r) {
  planning::ScheduleRequest q;
  q.zones = QueryZones(r);
  q.duration_s = QueryDuration(r, "duration", 1800);
  q.step_s = QueryDuration(r, "step", 900);
  return q;
}

// The plans of `days` days from `first`.
std::vector<planning::DaySchedule> PlanDays(ApiContext& context, const std::string& site,
                                            planning::ScheduleRequest q, maps::LocalDate first,
                                            int days) {
  const auto model = context.models.Get(site, context.sites.Get(site).data_version);
  std::vector<planning::DaySchedule> plans;
  for (int k = 0; k < days; ++k) {
    q.date = maps::AddDays(first, k);
    plans.push_back(planning::PlanDay(*model, context.config.RulesFor(site), q));
  }
  return plans;
}

// SEQUENCE is the site's data version and LAST-MODIFIED the end of its latest mission: what the
// plan was made from, so a calendar takes a re-plan as an update of the same events.
CalendarInfo CalendarInfoFor(ApiContext& context, const std::string& site_id) {
  const SiteSnapshot snapshot = context.sites.Get(site_id);
  CalendarInfo info{site_id,
                    snapshot.site.name,
                    snapshot.site.timezone,
                    context.clock->Now(),
                    snapshot.data_version,
                    0};
  for (const maps::Mission& m : context.store.ListMissions(site_id)) {
    if (m.ended && m.end_t) info.last_modified = std::max(info.last_modified, *m.end_t);
  }
  if (info.last_modified == 0) info.last_modified = info.stamp;
  return info;
}

ApiResponse CalendarResponse(const std::string& body) {
  ApiResponse response;
  response.content_type = "text/calendar; charset=utf-8";
  response.body = body;
  return response;
}

json ScheduleToJson(const std::string& site, const std::string& date,
                    const planning::ScheduleRequest& q, const planning::DaySchedule& plan) {
  json windows = json::array();
  for (const auto& w : plan.windows) {
    windows.push_back({{"zone", w.zone},
                       {"start", FormatRfc3339(w.window.start)},
                       {"end", FormatRfc3339(w.window.end)},
                       {"expected_people", w.window.expected_people},
                       {"confidence", w.window.confidence},
                       {"has_data", w.window.has_data},
                       {"model", ToString(w.window.model)}});
  }
  json allowed = json::array();
  for (const auto& [a, b] : plan.allowed) {
    allowed.push_back({{"start", FormatRfc3339(a)}, {"end", FormatRfc3339(b)}});
  }
  return {{"site", site},
          {"date", date},
          {"duration_s", q.duration_s},
          {"cleaning_time", allowed},
          {"windows", windows},
          {"unscheduled", plan.unscheduled}};
}

// A day's plan for one robot: a window per zone, as JSON or iCalendar for fleet schedulers.
ApiResponse ScheduleRoute(ApiContext& context, const ApiRequest& r) {
  const std::string& site = r.path_params.at("site");
  const auto date = r.Query("date");
  if (!date) throw InvalidInput("?date=YYYY-MM-DD (the site's local day) is required");
  const auto day = maps::ParseLocalDate(*date);
  if (!day) throw InvalidInput("?date= must be a date YYYY-MM-DD, got '" + *date + "'");
  const std::string format = r.Query("format").value_or(
      r.Header("accept").value_or("").find("text/calendar") != std::string::npos ? "ics" : "json");
  if (format != "ics" && format != "json") throw InvalidInput("?format= must be json or ics");
  const planning::ScheduleRequest q = QuerySchedule(r);
  const auto plans = PlanDays(context, site, q, *day, 1);
  if (format == "ics") {
    return CalendarResponse(ScheduleToICalendar(CalendarInfoFor(context, site), plans));
  }
  return JsonResponse(ScheduleToJson(site, *date, q, plans.front()));
}

json FeedToJson(const mapstore::TokenRecord& t) {
  return {{"name", t.name}, {"site", t.sites.front()}, {"created", FormatRfc3339(t.created_at)}};
}

// The site's feed of that name, or NotFound.
mapstore::TokenRecord RequireFeed(mapstore::MapStore& store, const std::string& site,
                                  const std::string& name) {
  for (const auto& t : store.ListTokens()) {
    if (t.name == name && t.role == "feed" && !t.revoked && t.sites == std::vector{site}) return t;
  }
  throw NotFound("site '" + site + "' has no calendar feed '" + name + "'", "feed-not-found");
}

void AddFeedManagement(Router& router, ApiContext& context) {
  mapstore::MapStore& store = context.store;
  router.Add(
      {"GET", "/api/v1/sites/{site}/calendar-feeds", kOperators, 0, [&store](const ApiRequest& r) {
         const std::string& site = r.path_params.at("site");
         store.GetSite(site);  // 404 for an unknown site
         json feeds = json::array();
         for (const auto& t : store.ListTokens()) {
           if (t.role == "feed" && !t.revoked && t.sites == std::vector{site}) {
             feeds.push_back(FeedToJson(t));
           }
         }
         return JsonResponse({{"feeds", feeds}});
       }});
  router.Add(
      {"POST", "/api/v1/sites/{site}/calendar-feeds", kOperators, 0, [&store](const ApiRequest& r) {
         const std::string& site = r.path_params.at("site");
         store.GetSite(site);
         const std::string name = RequireString(ParseJsonBody(r), "name", "");
         const std::string secret = IssueToken(store, name, Role::kFeed, "", {site});
         json feed = FeedToJson(RequireFeed(store, site, name));
         // Shown once, like any token: only its hash is kept.
         feed["url"] = "/api/v1/calendar-feeds/" + secret + "/schedule.ics";
         ApiResponse response = JsonResponse(feed, 201);
         response.headers.emplace_back("Cache-Control", "no-store");
         return response;
       }});
  router.Add({"DELETE", "/api/v1/sites/{site}/calendar-feeds/{name}", kOperators, 0,
              [&store](const ApiRequest& r) {
                const std::string& name = r.path_params.at("name");
                RequireFeed(store, r.path_params.at("site"), name);
                store.RevokeToken(name);
                ApiResponse response;
                response.status = 204;
                response.content_type.clear();
                return response;
              }});
}

// The feed itself: today and the next days of the site (its local days), from the secret URL.
ApiResponse FeedRoute(ApiContext& context, const ApiRequest& r) {
  const auto who = context.auth.Authenticate(r.path_params.at("token"));
  if (!who || who->role != Role::kFeed || who->sites.size() != 1) {
    throw NotFound("no calendar feed at this address (it may have been revoked)", "feed-not-found");
  }
  const std::string& site = who->sites.front();
  const SiteSnapshot snapshot = context.sites.Get(site);
  const maps::LocalDate today = maps::LocalDateAt(snapshot.site.timezone, context.clock->Now());
  const auto plans = PlanDays(context, site, QuerySchedule(r), today, QueryDays(r, 7));
  return CalendarResponse(ScheduleToICalendar(CalendarInfoFor(context, site), plans));
}

}  // namespace

void AddScheduleRoutes(Router& router, ApiContext& context) {
  router.Add({"GET", "/api/v1/sites/{site}/schedule", kReaders, 0,
              [&context](const ApiRequest& r) { return ScheduleRoute(context, r); }});
  AddFeedManagement(router, context);
  router.Add({"GET",
              "/api/v1/calendar-feeds/{token}/schedule.ics",
              {},
              0,
              [&context](const ApiRequest& r) { return FeedRoute(context, r); }});
}

}  // namespace cleanmap::api
