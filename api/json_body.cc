#include "api/json_body.h"

#include <cmath>

#include "common/errors.h"
#include "common/time_format.h"
#include "mapstore/limits.h"

namespace cleanmap::api {

using nlohmann::json;

json ParseJsonBody(const ApiRequest& request) {
  const std::string type = request.Header("content-type").value_or("");
  if (type.rfind("application/json", 0) != 0) {
    throw ApiError(415, "Unsupported media type",
                   "send the body as Content-Type: application/json" +
                       (type.empty() ? std::string() : " (got '" + type + "')"));
  }
  try {
    return json::parse(request.body);
  } catch (const json::parse_error& e) {
    throw InvalidInput("the body is not valid JSON: parse error at byte " + std::to_string(e.byte));
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    std::string what = e.what();
    const size_t close = what.find("] ");
    if (close != std::string::npos) what = what.substr(close + 2);
    throw InvalidInput("the body is not valid JSON: " + what);
  }
}

namespace {

const json& Field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object()) throw InvalidInput(where + " must be an object");
  const auto it = object.find(key);
  if (it == object.end()) throw InvalidInput(where + "/" + key + " is missing");
  return *it;
}

const json& RequireArray(const json& body, const std::string& where) {
  if (!body.is_array())
    throw InvalidInput((where.empty() ? "the body" : where) + " must be an array");
  return body;
}

}  // namespace

double RequireNumber(const json& object, const char* key, const std::string& where) {
  const json& v = Field(object, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InvalidInput(where + "/" + key + " must be a finite number");
  }
  return v.get<double>();
}

double RequireInstant(const json& object, const char* key, const std::string& where) {
  const json& v = Field(object, key, where);
  if (v.is_number() && std::isfinite(v.get<double>())) return v.get<double>();
  if (v.is_string()) {
    if (const auto t = ParseRfc3339(v.get<std::string>())) return *t;
  }
  throw InvalidInput(where + "/" + key + " must be an RFC 3339 time or Unix seconds");
}

std::optional<double> OptionalInstant(const json& object, const char* key,
                                      const std::string& where) {
  if (!object.is_object() || !object.contains(key) || object[key].is_null()) return std::nullopt;
  return RequireInstant(object, key, where);
}

std::string RequireString(const json& object, const char* key, const std::string& where) {
  const json& v = Field(object, key, where);
  if (!v.is_string()) throw InvalidInput(where + "/" + key + " must be a string");
  return v.get<std::string>();
}

std::vector<maps::Pose> ParsePoses(const json& body) {
  std::vector<maps::Pose> poses;
  for (size_t k = 0; k < RequireArray(body, "").size(); ++k) {
    const std::string at = "/" + std::to_string(k);
    const json& p = body[k];
    poses.push_back({RequireInstant(p, "t", at), RequireNumber(p, "x", at),
                     RequireNumber(p, "y", at), RequireNumber(p, "yaw", at)});
  }
  return poses;
}

DetectionBatch ParseDetections(const json& body) {
  if (!body.is_object()) throw InvalidInput("the body must be an object");
  DetectionBatch batch;
  batch.detector = RequireString(body, "detector", "");
  const json& list = Field(body, "detections", "");
  if (!list.is_array()) throw InvalidInput("/detections must be an array");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string at = "/detections/" + std::to_string(k);
    const json& d = list[k];
    if (!d.is_object()) throw InvalidInput(at + " must be an object");
    maps::Detection out;
    out.t = RequireInstant(d, "t", at);
    const bool polar = d.contains("range") || d.contains("bearing");
    if (polar == (d.contains("x") || d.contains("y"))) {
      throw InvalidInput(at + " needs either x and y (map frame) or range and bearing");
    }
    if (polar) {
      const double range = RequireNumber(d, "range", at);
      const double bearing = RequireNumber(d, "bearing", at);
      if (range < 0) throw InvalidInput(at + "/range must be >= 0");
      const json& sensor = Field(d, "sensor", at);
      out.sensor_x = RequireNumber(sensor, "x", at + "/sensor");
      out.sensor_y = RequireNumber(sensor, "y", at + "/sensor");
      out.sensor_yaw = RequireNumber(sensor, "yaw", at + "/sensor");
      out.x = out.sensor_x + range * std::cos(out.sensor_yaw + bearing);
      out.y = out.sensor_y + range * std::sin(out.sensor_yaw + bearing);
    } else {
      out.x = RequireNumber(d, "x", at);
      out.y = RequireNumber(d, "y", at);
    }
    if (d.contains("z")) out.z = RequireNumber(d, "z", at);
    if (d.contains("probability")) out.probability = RequireNumber(d, "probability", at);
    batch.detections.push_back(out);
  }
  return batch;
}

std::vector<maps::Track> ParseTracks(const json& body) {
  std::vector<maps::Track> tracks;
  for (size_t k = 0; k < RequireArray(body, "").size(); ++k) {
    const std::string at = "/" + std::to_string(k);
    const json& t = body[k];
    maps::Track track;
    const json& id = Field(t, "track_id", at);
    if (id.is_string()) {
      track.id = id.get<std::string>();
    } else if (id.is_number_unsigned()) {  // as sent: 2^64 - 1 must not read as -1
      track.id = std::to_string(id.get<uint64_t>());
    } else if (id.is_number_integer()) {
      track.id = std::to_string(id.get<int64_t>());
    } else {
      throw InvalidInput(at + "/track_id must be a string or an integer");
    }
    const json& points = RequireArray(Field(t, "points", at), at + "/points");
    for (size_t n = 0; n < points.size(); ++n) {
      const std::string pat = at + "/points/" + std::to_string(n);
      track.points.push_back({RequireInstant(points[n], "t", pat),
                              RequireNumber(points[n], "x", pat),
                              RequireNumber(points[n], "y", pat)});
    }
    tracks.push_back(std::move(track));
  }
  return tracks;
}

// A dirt observation's optional pixel count (its weight in the dirt filter), 1 when absent.
int OptionalSamples(const json& o, const std::string& at) {
  if (!o.contains("samples")) return 1;
  const json& v = o["samples"];
  if (!v.is_number_integer() || v.get<int64_t>() < 1 ||
      v.get<int64_t>() > mapstore::kMaxDirtSamples) {
    throw InvalidInput(at + "/samples must be an integer 1.." +
                       std::to_string(mapstore::kMaxDirtSamples));
  }
  return static_cast<int>(v.get<int64_t>());
}

std::vector<maps::DirtObservation> ParseDirt(const json& body) {
  std::vector<maps::DirtObservation> dirt;
  for (size_t k = 0; k < RequireArray(body, "").size(); ++k) {
    const std::string at = "/" + std::to_string(k);
    const json& o = body[k];
    const json& dirty = Field(o, "dirty", at);
    if (!dirty.is_boolean()) throw InvalidInput(at + "/dirty must be true or false");
    dirt.push_back({RequireInstant(o, "t", at), RequireNumber(o, "x", at),
                    RequireNumber(o, "y", at), RequireNumber(o, "score", at), dirty.get<bool>(),
                    OptionalSamples(o, at)});
  }
  return dirt;
}

maps::Zone ParseZone(const json& body) {
  maps::Zone zone;
  zone.name = RequireString(body, "name", "");
  const json& polygon = RequireArray(Field(body, "polygon", ""), "/polygon");
  for (size_t k = 0; k < polygon.size(); ++k) {
    const json& v = polygon[k];
    const std::string at = "/polygon/" + std::to_string(k);
    if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()) {
      zone.polygon.push_back({v[0].get<double>(), v[1].get<double>()});
    } else if (v.is_object()) {
      zone.polygon.push_back({RequireNumber(v, "x", at), RequireNumber(v, "y", at)});
    } else {
      throw InvalidInput(at + " must be [x, y] or {\"x\": .., \"y\": ..} in metres");
    }
    if (!std::isfinite(zone.polygon.back().x) || !std::isfinite(zone.polygon.back().y)) {
      throw InvalidInput(at + " must be finite");
    }
  }
  return zone;
}

maps::Site ParseSite(const json& body) {
  maps::Site site;
  site.id = RequireString(body, "id", "");
  site.timezone = RequireString(body, "timezone", "");
  if (body.contains("name")) site.name = RequireString(body, "name", "");
  if (body.contains("cell_size")) site.cell_size = RequireNumber(body, "cell_size", "");
  if (body.contains("slot_minutes")) {
    const json& v = body["slot_minutes"];
    if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > 1440) {
      throw InvalidInput("/slot_minutes must be an integer from 1 to 1440");
    }
    site.slot_minutes = static_cast<int>(v.get<int64_t>());
  }
  if (body.contains("opening_hours")) site.opening_hours = ParseOpeningHours(body["opening_hours"]);
  if (body.contains("floor_image_days")) site.floor_image_days = ParseFloorImageDays(body);
  return site;
}

int ParseFloorImageDays(const json& body) {
  const json& v = body["floor_image_days"];
  if (!v.is_number_integer() || v.get<int64_t>() < 0 ||
      v.get<int64_t>() > mapstore::kMaxFloorImageDays) {
    throw InvalidInput("/floor_image_days must be an integer from 0 (floor images not kept) to " +
                       std::to_string(mapstore::kMaxFloorImageDays));
  }
  return static_cast<int>(v.get<int64_t>());
}

std::optional<maps::WeeklyHours> ParseOpeningHours(const json& v) {
  if (v.is_null()) return std::nullopt;
  if (!v.is_array() || v.empty() || v.size() > 64) {
    throw InvalidInput("/opening_hours must be null or 1..64 lines like \"mon-fri 08:00-20:00\"");
  }
  std::vector<std::string> lines;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string() || v[i].get_ref<const std::string&>().size() > 256) {
      throw InvalidInput("/opening_hours/" + std::to_string(i) +
                         " must be a string of at most 256");
    }
    lines.push_back(v[i].get<std::string>());
  }
  try {
    return maps::ParseWeeklyHours(lines);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("/opening_hours: ") + e.what());
  }
}

json InstantToJson(std::optional<double> t) { return t ? json(FormatRfc3339(*t)) : json(nullptr); }

json SiteToJson(const maps::Site& site) {
  return {{"id", site.id},
          {"name", site.name},
          {"timezone", site.timezone},
          {"cell_size", site.cell_size},
          {"slot_minutes", site.slot_minutes},
          {"slot_count", maps::kMinutesPerWeek / site.slot_minutes},
          {"opening_hours",
           site.opening_hours ? json(maps::FormatWeeklyHours(*site.opening_hours)) : json(nullptr)},
          {"floor_image_days", site.floor_image_days}};
}

json MissionToJson(const mapstore::MissionSummary& s) {
  return {{"id", s.mission.id},
          {"site", s.mission.site_id},
          {"robot", s.mission.robot},
          {"start", InstantToJson(s.mission.start_t)},
          {"end", InstantToJson(s.mission.end_t)},
          {"ended", s.mission.ended},
          {"poses", s.pose_count},
          {"tracks", s.track_count},
          {"track_points", s.track_point_count},
          {"dirt_observations", s.dirt_observation_count},
          {"floor_objects", s.floor_object_count},
          {"detections", s.detection_count}};
}

json ZoneToJson(const maps::Zone& zone) {
  json polygon = json::array();
  for (const auto& p : zone.polygon) polygon.push_back({p.x, p.y});
  return {{"name", zone.name}, {"polygon", polygon}};
}

double QueryDuration(const ApiRequest& r, const std::string& name, double fallback) {
  const auto text = r.Query(name);
  if (!text) return fallback;
  const auto d = ParseIsoDuration(*text);
  if (!d) {
    throw InvalidInput("?" + name +
                       "= must be an ISO 8601 duration such as PT45M or PT1H30M, got '" + *text +
                       "'");
  }
  return *d;
}

ApiResponse JsonResponse(const json& body, int status) {
  ApiResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

}  // namespace cleanmap::api
