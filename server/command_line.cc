#include "server/command_line.h"

#include <charconv>
#include <cmath>

#include "common/errors.h"

namespace cleanmap::server {

CommandLine::CommandLine(const std::vector<std::string>& args, const std::set<std::string>& allowed,
                         const std::set<std::string>& flags) {
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    if (flags.count(a)) {
      flags_.insert(a);
      continue;
    }
    if (!allowed.count(a)) throw InvalidInput("unknown option " + a);
    if (k + 1 >= args.size()) throw InvalidInput("option " + a + " needs a value");
    options_[a] = args[++k];
  }
}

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
