#include "maps/layers.h"

#include <array>
#include <utility>

namespace cleanmap::maps {
namespace {

constexpr std::array<std::pair<LayerName, std::string_view>, 8> kNames = {{
    {LayerName::kPasses, "passes"},
    {LayerName::kPersonSeconds, "person_seconds"},
    {LayerName::kObservedSeconds, "observed_seconds"},
    {LayerName::kPresence, "presence"},
    {LayerName::kDirt, "dirt"},
    {LayerName::kDirtObserved, "dirt_observed"},
    {LayerName::kDirtDirty, "dirt_dirty"},
    {LayerName::kDirtScore, "dirt_score"},
}};

}  // namespace

std::optional<LayerName> ParseLayerName(std::string_view name) {
  for (const auto& [layer, text] : kNames) {
    if (text == name) return layer;
  }
  return std::nullopt;
}

std::string_view ToString(LayerName name) {
  for (const auto& [layer, text] : kNames) {
    if (layer == name) return text;
  }
  return "unknown";
}

const char* ToString(CellPresenceModel model) {
  switch (model) {
    case CellPresenceModel::kFremen:
      return "fremen";
    case CellPresenceModel::kBest:
      return "best";
    case CellPresenceModel::kHistogram:
      break;
  }
  return "histogram";
}

std::optional<CellPresenceModel> ParseCellPresenceModel(std::string_view name) {
  for (CellPresenceModel m :
       {CellPresenceModel::kHistogram, CellPresenceModel::kFremen, CellPresenceModel::kBest}) {
    if (name == ToString(m)) return m;
  }
  return std::nullopt;
}

}  // namespace cleanmap::maps
