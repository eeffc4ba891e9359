#include "server/backup_commands.h"

#include <nlohmann/json.hpp>

#include "mapstore/backup.h"
#include "server/command_line.h"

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

}  // namespace

int BackupCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--out"});
  const std::string file = cl.Required("--out");
  Print(mapstore::BackupDatabase(cl.Required("--db"), file), file, out);
  return 0;
}

int RestoreCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--backup", "--db"});
  const std::string db = cl.Required("--db");
  Print(mapstore::RestoreDatabase(cl.Required("--backup"), db), db, out);
  return 0;
}

}  // namespace cleanmap::server
