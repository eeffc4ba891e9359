// The JSON bodies of the ingest and zone routes (api/json_body.h): arbitrary bytes as a body, then
// every parser a route would use on it. Bad input must become InvalidInput (a 400), never a crash
// or any other exception.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "api/json_body.h"
#include "common/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  api::ApiRequest request;
  request.method = "POST";
  request.path = "/fuzz";
  request.headers.emplace("content-type", "application/json");
  request.body.assign(reinterpret_cast<const char*>(data), size);
  nlohmann::json body;
  try {
    body = api::ParseJsonBody(request);
  } catch (const InvalidInput&) {
    return 0;
  } catch (const api::ApiError&) {
    return 0;  // e.g. 415
  }
  auto each = [&](auto&& parse) {
    try {
      parse();
    } catch (const InvalidInput&) {
    } catch (const api::ApiError&) {
    }
  };
  each([&] { (void)api::ParsePoses(body); });
  each([&] { (void)api::ParseTracks(body); });
  each([&] { (void)api::ParseDetections(body); });
  each([&] { (void)api::ParseDirt(body); });
  each([&] { (void)api::ParseZone(body); });
  each([&] { (void)api::ParseSite(body); });
  return 0;
}
