// JSON request bodies to map-store records and map-store records to JSON. Every rejection names
// the offending place as a JSON pointer (e.g. `/3/points/7/x must be a finite number`).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "api/api_types.h"
#include "mapstore/map_store.h"
#include "mapstore/types.h"

namespace cleanmap::api {

// 415 unless the body is declared JSON; 400 with the parser's position if it does not parse.
nlohmann::json ParseJsonBody(const ApiRequest& request);

double RequireNumber(const nlohmann::json& object, const char* key, const std::string& where);
// A JSON number (Unix seconds) or an RFC 3339 string.
double RequireInstant(const nlohmann::json& object, const char* key, const std::string& where);
std::optional<double> OptionalInstant(const nlohmann::json& object, const char* key,
                                      const std::string& where);
std::string RequireString(const nlohmann::json& object, const char* key, const std::string& where);

std::vector<maps::Pose> ParsePoses(const nlohmann::json& body);
std::vector<maps::Track> ParseTracks(const nlohmann::json& body);

// {"detector": name, "detections": [{t, x, y} | {t, range, bearing, sensor: {x, y, yaw}}, ...]}
// with optional z and probability; range/bearing detections are placed in the map frame and keep
// their sensor pose.
struct DetectionBatch {
  std::string detector;
  std::vector<maps::Detection> detections;
};
DetectionBatch ParseDetections(const nlohmann::json& body);
std::vector<maps::DirtObservation> ParseDirt(const nlohmann::json& body);
maps::Zone ParseZone(const nlohmann::json& body);
maps::Site ParseSite(const nlohmann::json& body);
// null, or the lines of maps/weekly_hours.h ("mon-sat 08:00-21:00"); InvalidInput otherwise.
std::optional<maps::WeeklyHours> ParseOpeningHours(const nlohmann::json& value);
// The body's floor_image_days: an integer from 0 to mapstore::kMaxFloorImageDays.
int ParseFloorImageDays(const nlohmann::json& body);

nlohmann::json SiteToJson(const maps::Site& site);
nlohmann::json MissionToJson(const mapstore::MissionSummary& summary);
nlohmann::json ZoneToJson(const maps::Zone& zone);
nlohmann::json InstantToJson(std::optional<double> t);

// ?name= as an ISO 8601 duration in seconds (fallback when absent); InvalidInput if malformed.
double QueryDuration(const ApiRequest& r, const std::string& name, double fallback);

// JSON body with status.
ApiResponse JsonResponse(const nlohmann::json& body, int status = 200);

}  // namespace cleanmap::api
