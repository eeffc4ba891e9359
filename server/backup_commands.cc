#include "server/backup_commands.h"

#include <nlohmann/json.hpp>

#include "mapstore/backup.h"
#include "server/store_options.h"

namespace cleanmap::server {
namespace {

void Print(const mapstore::BackupReport& report, const std::string& file, std::ostream& out) {
  out << nlohmann::json{{"file", file},
                        {"pages", report.pages},
                        {"bytes", report.bytes},
                        {"schema_version", report.schema_version},
                        {"integrity", "ok"}}
             .dump()
      << "\n";
}

int BackupCommand(const CommandLine& cl, std::ostream& out) {
  const std::string file = cl.Required("--out");
  Print(mapstore::BackupDatabase(StoreConfig(cl, StoreAccess::kRead).path, file), file, out);
  return 0;
}

int RestoreCommand(const CommandLine& cl, std::ostream& out) {
  const std::string db = cl.Required("--db");
  Print(mapstore::RestoreDatabase(cl.Required("--backup"), db), db, out);
  return 0;
}

}  // namespace

std::vector<CommandSpec> BackupCommands() {
  return {
      {"backup",
       "Write a checked copy of a database (safe while the server runs)",
       {RequiredOption("--db", "the map store (SQLite file)"),
        RequiredOption("--out", "the backup file")},
       "",
       BackupCommand},
      {"restore",
       "Put a backup back in place of a database (stop the server first)",
       {RequiredOption("--backup", "the backup file"),
        RequiredOption("--db", "the map store to replace")},
       "",
       RestoreCommand},
  };
}

}  // namespace cleanmap::server
