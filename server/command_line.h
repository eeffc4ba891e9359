// Parses `--name value` options and positional arguments, and reports what is missing or unknown.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cleanmap::server {

class CommandLine {
 public:
  // `flags` take no value (e.g. --candidates); every other `--name` takes the next argument.
  // Throws InvalidInput for an option outside `allowed`, or one missing its value.
  CommandLine(const std::vector<std::string>& args, const std::set<std::string>& allowed,
              const std::set<std::string>& flags = {});

  std::string Required(const std::string& name) const;
  std::optional<std::string> Optional(const std::string& name) const;
  double Number(const std::string& name, double fallback) const;
  int Integer(const std::string& name, int fallback) const;
  bool Flag(const std::string& name) const { return flags_.count(name) > 0; }
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> options_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace cleanmap::server
