#include "server/token_commands.h"

#include <algorithm>

#include "api/auth.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "server/store_options.h"

namespace cleanmap::server {
namespace {

using mapstore::MapStore;

int TokenCreate(const CommandLine& cl, std::ostream& out) {
  const std::string role_text = cl.Required("--role");
  const auto role = api::ParseRole(role_text);
  // Feeds answer at a URL that holds their secret: the API makes them and prints that URL.
  if (!role || *role == api::Role::kFeed) {
    throw InvalidInput("--role must be robot, operator or viewer, not '" + role_text +
                       "' (calendar feeds are made with POST /api/v1/sites/SITE/calendar-feeds)");
  }
  std::vector<std::string> sites;
  const std::string site_list = cl.Optional("--sites").value_or("");
  for (size_t start = 0; start < site_list.size();) {
    const size_t comma = std::min(site_list.find(',', start), site_list.size());
    if (comma > start) sites.push_back(site_list.substr(start, comma - start));
    start = comma + 1;
  }
  const std::string robot = cl.Optional("--robot").value_or("");
  if (!robot.empty() && *role != api::Role::kRobot) {
    throw InvalidInput("--robot scopes robot tokens; this one is a " + role_text + " token");
  }
  MapStore store(StoreConfig(cl, StoreAccess::kCreate));
  out << api::IssueToken(store, cl.Required("--name"), *role, robot, sites) << "\n";
  return 0;
}

int TokenRevoke(const CommandLine& cl, std::ostream& out) {
  MapStore store(StoreConfig(cl, StoreAccess::kUpdate));
  const std::string name = cl.Required("--name");
  if (!store.RevokeToken(name)) throw NotFound("no active token named '" + name + "'");
  out << "revoked token " << name << "\n";
  return 0;
}

int TokenList(const CommandLine& cl, std::ostream& out) {
  MapStore store(StoreConfig(cl, StoreAccess::kRead));
  out << "name,role,created,revoked,robot,sites\n";
  for (const auto& t : store.ListTokens()) {
    std::string sites;
    for (const auto& site : t.sites) sites += (sites.empty() ? "" : " ") + site;
    out << t.name << "," << t.role << "," << FormatRfc3339(t.created_at) << ","
        << (t.revoked ? "yes" : "no") << "," << (t.robot.empty() ? "*" : t.robot) << ","
        << (sites.empty() ? "*" : sites) << "\n";
  }
  return 0;
}

}  // namespace

std::vector<CommandSpec> TokenCommands() {
  const OptionSpec db = RequiredOption("--db", "the map store (SQLite file)");
  return {
      {"token create",
       "Create an API token and print it (once)",
       {db, RequiredOption("--role", "robot, operator or viewer"),
        RequiredOption("--name", "a unique name to revoke it by"),
        Option("--robot",
               "robot tokens: the one robot it acts for (it may write only that "
               "robot's missions); default: any robot"),
        Option("--sites", "comma-separated site ids it may touch; default: every site")},
       "",
       TokenCreate},
      {"token revoke",
       "Revoke a token by name",
       {db, RequiredOption("--name", "its name")},
       "",
       TokenRevoke},
      {"token list", "List tokens (never their secrets) as CSV", {db}, "", TokenList},
  };
}

}  // namespace cleanmap::server
