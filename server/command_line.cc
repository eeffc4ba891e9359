#include "server/command_line.h"

#include <charconv>
#include <cmath>

#include "common/errors.h"

namespace cleanmap::server {

std::string CommandLine::Required(const std::string& name) const {
  const auto it = options_.find(name);
  if (it == options_.end()) throw InvalidInput("missing required option " + name);
  return it->second;
}

std::optional<std::string> CommandLine::Optional(const std::string& name) const {
  const auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

double CommandLine::Number(const std::string& name, double fallback) const {
  const auto text = Optional(name);
  if (!text) return fallback;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || ptr != text->data() + text->size() || !std::isfinite(v)) {
    throw InvalidInput("option " + name + ": '" + *text + "' is not a number");
  }
  return v;
}

int CommandLine::Integer(const std::string& name, int fallback) const {
  const auto text = Optional(name);
  if (!text) return fallback;
  int v = 0;
  const auto [ptr, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || ptr != text->data() + text->size()) {
    throw InvalidInput("option " + name + ": '" + *text + "' is not an integer");
  }
  return v;
}

}  // namespace cleanmap::server
