#include "server/token_commands.h"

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
  if (!role)
    throw InvalidInput("--role must be robot, operator or viewer, not '" + role_text + "'");
  MapStore store(StoreConfig(cl, StoreAccess::kCreate));
  out << api::IssueToken(store, cl.Required("--name"), *role) << "\n";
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
  out << "name,role,created,revoked\n";
  for (const auto& t : store.ListTokens()) {
    out << t.name << "," << t.role << "," << FormatRfc3339(t.created_at) << ","
        << (t.revoked ? "yes" : "no") << "\n";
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
        RequiredOption("--name", "a unique name to revoke it by")},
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
