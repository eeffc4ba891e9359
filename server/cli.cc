#include "server/cli.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <map>

#include "common/errors.h"
#include "server/backup_commands.h"
#include "server/command_line.h"
#include "server/floor_commands.h"
#include "server/laser_commands.h"
#include "server/lidar_commands.h"
#include "server/map_commands.h"
#include "server/planning_commands.h"
#include "server/replay_commands.h"
#include "server/rgbd_commands.h"
#include "server/serve.h"
#include "server/sim_commands.h"
#include "server/site_commands.h"
#include "server/token_commands.h"
#include "server/tracking_commands.h"

#ifndef CLEANMAP_VERSION
#error "CLEANMAP_VERSION is set by server/CMakeLists.txt from the project's version"
#endif

namespace cleanmap::server {
namespace {

constexpr const char* kFooter = R"(
layers: passes, person_seconds, observed_seconds, presence, dirt, dirt_observed, dirt_dirty,
        dirt_score (per mission only)
slots:  mon-00 ... sun-23 for hourly slots (mon-00:30 style for shorter ones), in site local time
times:  RFC 3339 (2026-12-07T10:15:00+01:00) or Unix seconds
exit:   0 done, 2 bad arguments or input, 3 not found, 4 conflict, 5 database error)";

std::vector<CommandSpec> AllCommands() {
  std::vector<CommandSpec> all;
  for (auto group :
       {SiteCommands(), TokenCommands(), ServeCommands(), ReplayCommands(), SimCommands(),
        LidarCommands(), LaserCommands(), TrackingCommands(), FloorCommands(), RgbdCommands(),
        MapCommands(), PlanningCommands(), BackupCommands()}) {
    for (auto& c : group) all.push_back(std::move(c));
  }
  return all;
}

// What the parser filled in for one command, kept where CLI11 can write to it.
struct ParsedCommand {
  const CommandSpec* spec = nullptr;
  CLI::App* app = nullptr;
  std::map<std::string, std::string> values;
  std::map<std::string, bool> flags;
  std::vector<std::string> positional;

  CommandLine ToCommandLine() const {
    std::map<std::string, std::string> given;
    std::set<std::string> set_flags;
    for (const auto& [name, value] : values) {
      if (app->get_option(name)->count() > 0) given[name] = value;
    }
    for (const auto& [name, on] : flags) {
      if (on) set_flags.insert(name);
    }
    return CommandLine(std::move(given), std::move(set_flags), positional);
  }
};

// "site create" is the subcommand "create" of "site"; nouns are made once.
CLI::App* SubcommandFor(CLI::App& root, const std::string& name, const std::string& help) {
  const size_t space = name.find(' ');
  if (space == std::string::npos) return root.add_subcommand(name, help);
  const std::string noun = name.substr(0, space);
  const auto named = root.get_subcommands([&](CLI::App* a) { return a->get_name() == noun; });
  CLI::App* parent = named.empty() ? nullptr : named.front();
  if (parent == nullptr) {
    parent = root.add_subcommand(noun, "");
    parent->require_subcommand(1);
  }
  const std::string verb = name.substr(space + 1);
  const std::string listed = parent->get_description();
  parent->description(listed.empty() ? noun + " " + verb : listed + "|" + verb);
  return parent->add_subcommand(verb, help);
}

void Declare(CLI::App& root, ParsedCommand& command) {
  const CommandSpec& spec = *command.spec;
  command.app = SubcommandFor(root, spec.name, spec.help);
  for (const OptionSpec& o : spec.options) {
    if (o.flag) {
      command.app->add_flag(o.name, command.flags[o.name], o.help);
    } else {
      CLI::Option* option = command.app->add_option(o.name, command.values[o.name], o.help);
      if (o.required) option->required();
    }
  }
  if (!spec.positionals.empty()) {
    command.app->add_option("paths", command.positional, spec.positionals);
  }
}

int Fail(std::ostream& err, const std::string& command, const std::string& message, int code) {
  err << "cleanmap " << command << ": " << message << "\n";
  return code;
}

}  // namespace

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const std::vector<CommandSpec> specs = AllCommands();
  CLI::App root("cleanmap: an environment-mapping server for cleaning robots", "cleanmap");
  root.set_version_flag("--version", CLEANMAP_VERSION);
  root.require_subcommand(1);
  root.footer(kFooter);
  std::vector<ParsedCommand> commands(specs.size());
  for (size_t k = 0; k < specs.size(); ++k) {
    commands[k].spec = &specs[k];
    Declare(root, commands[k]);
  }
  if (args.empty()) {
    err << root.help();
    return 2;
  }
  if (args.size() == 1 && args[0] == "help") {
    out << root.help();
    return 0;
  }
  const std::string& first = args[0];
  if (first.rfind("-", 0) != 0 &&
      root.get_subcommands([&](CLI::App* a) { return a->get_name() == first; }).empty()) {
    err << "cleanmap: unknown command '" << first << "' (cleanmap --help lists them)\n";
    return 2;
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them back to front
  try {
    root.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return root.exit(e, out, err) == 0 ? 0 : 2;
  }
  const auto chosen = std::find_if(commands.begin(), commands.end(),
                                   [](const ParsedCommand& c) { return c.app->parsed(); });
  if (chosen == commands.end()) return Fail(err, args[0], "no command given", 2);
  const std::string& name = chosen->spec->name;
  try {
    return chosen->spec->run(chosen->ToCommandLine(), out);
  } catch (const InvalidInput& e) {
    return Fail(err, name, e.what(), 2);
  } catch (const UnreadableRecording& e) {
    return Fail(err, name, e.what(), 2);
  } catch (const ModelUnavailable& e) {
    return Fail(err, name, e.what(), 2);
  } catch (const NotFound& e) {
    return Fail(err, name, e.what(), 3);
  } catch (const Conflict& e) {
    return Fail(err, name, e.what(), 4);
  } catch (const StorageError& e) {
    return Fail(err, name, std::string("database error: ") + e.what(), 5);
  } catch (const std::exception& e) {
    // A port in use, an address not on this machine, an unreadable file: said, not aborted on.
    return Fail(err, name, e.what(), 1);
  }
}

}  // namespace cleanmap::server
