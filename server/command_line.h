// What each `cleanmap` command accepts, declared once beside its handler. RunCli (cli.cc) builds a
// CLI11 parser from these declarations, so `--help` text, `--opt=value`, required options and the
// refusal of unknown or extra arguments all come from one place and cannot drift from the code.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace cleanmap::server {

// The options and positional arguments one command was given, already checked by the parser.
class CommandLine {
 public:
  CommandLine(std::map<std::string, std::string> options, std::set<std::string> flags,
              std::vector<std::string> positional)
      : options_(std::move(options)),
        flags_(std::move(flags)),
        positional_(std::move(positional)) {}

  // InvalidInput "missing required option NAME" for options only some forms of a command need
  // (the parser checks the ones every form needs).
  std::string Required(const std::string& name) const;
  std::optional<std::string> Optional(const std::string& name) const;
  double Number(const std::string& name, double fallback) const;  // InvalidInput if not a number
  int Integer(const std::string& name, int fallback) const;
  bool Flag(const std::string& name) const { return flags_.count(name) > 0; }
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> options_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

struct OptionSpec {
  std::string name;  // "--db"
  std::string help;
  bool required = false;
  bool flag = false;  // takes no value
};

inline OptionSpec RequiredOption(std::string name, std::string help) {
  return {std::move(name), std::move(help), true, false};
}
inline OptionSpec Option(std::string name, std::string help) {
  return {std::move(name), std::move(help), false, false};
}
inline OptionSpec FlagOption(std::string name, std::string help) {
  return {std::move(name), std::move(help), false, true};
}

struct CommandSpec {
  std::string name;  // one word, or two for a noun and its verb ("site create")
  std::string help;
  std::vector<OptionSpec> options;
  std::string positionals;  // what the positional arguments are; empty: none accepted
  std::function<int(const CommandLine&, std::ostream&)> run;
};

}  // namespace cleanmap::server
