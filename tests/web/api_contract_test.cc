// The API against its OpenAPI description: a real `cleanmap serve` on an empty database, driven by
// contract.mjs, which creates its sites, zones and missions through the API, calls every operation
// of api/openapi.yaml (successes and the errors each one has) and validates every answer's
// status, media type and body against the document. The script's output is printed; any
// mismatch fails the test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "api/auth.h"
#include "mapstore/map_store.h"
#include "tests/testing/node_script.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

// Single-quoted for the shell: the source tree may sit under a path with spaces.
std::string Quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

struct Tokens {
  std::string op, robot, viewer, scoped;
};

// One token per role, as `cleanmap token create` would store them, and an operator token scoped
// to a site the script never touches: its every call naming a site or mission must be a 403.
Tokens CreateTokens(const std::string& db) {
  mapstore::MapStoreConfig config;
  config.path = db;
  mapstore::MapStore store(config);
  Tokens t{api::GenerateToken(), api::GenerateToken(), api::GenerateToken(), api::GenerateToken()};
  store.CreateToken({"contract-operator", "operator", api::HashToken(t.op), 0, false, "", {}});
  store.CreateToken({"contract-robot", "robot", api::HashToken(t.robot), 0, false, "", {}});
  store.CreateToken({"contract-viewer", "viewer", api::HashToken(t.viewer), 0, false, "", {}});
  store.CreateToken({"contract-elsewhere",
                     "operator",
                     api::HashToken(t.scoped),
                     0,
                     false,
                     "",
                     {"contract-elsewhere"}});
  return t;
}

TEST(ApiContractTest, EveryOperationAnswersAsTheOpenApiDocumentSays) {
  const std::string source = testing::SourceDir();
  const std::string script = source + "/tests/web/contract.mjs";
  std::string version;
  const bool have_node = testing::RunCommand("node --version", &version) == 0;
  const bool have_modules =
      std::filesystem::exists(source + "/tests/web/node_modules/ajv") &&
      std::filesystem::exists(source + "/tests/web/node_modules/yaml") &&
      std::filesystem::exists(source +
                              "/tests/web/node_modules/@seriousme/openapi-schema-validator");
  // scripts/test.sh installs both; without them the contract would go unchecked.
  ASSERT_TRUE(have_node) << "node is not installed: scripts/install-deps.sh --test installs it";
  ASSERT_TRUE(have_modules) << "tests/web/node_modules is incomplete: scripts/test.sh runs npm";
  testing::TempDir dir("api_contract");
  const Tokens tokens = CreateTokens(dir.File("map.db"));
  testing::ServerProcess server(dir.File("map.db"));
  const std::string command =
      "CLEANMAP_URL=" + Quoted("http://127.0.0.1:" + std::to_string(server.port())) +
      " CLEANMAP_OPERATOR_TOKEN=" + Quoted(tokens.op) +
      " CLEANMAP_ROBOT_TOKEN=" + Quoted(tokens.robot) +
      " CLEANMAP_VIEWER_TOKEN=" + Quoted(tokens.viewer) +
      " CLEANMAP_SCOPED_TOKEN=" + Quoted(tokens.scoped) +
      " CLEANMAP_DATA_DIR=" + Quoted(source + "/../shared/data") + " node " + Quoted(script) + " " +
      Quoted(source + "/api/openapi.yaml");
  std::string output;
  const int status = testing::RunCommand(command, &output);
  std::cout << output;
  EXPECT_EQ(status, 0) << "contract.mjs found mismatches (listed above)";
  EXPECT_NE(output.find("contract: all checks passed"), std::string::npos);
  // The server survived every request, bad ones included, and stops cleanly.
  EXPECT_EQ(server.Terminate(), 0);
}

}  // namespace
}  // namespace cleanmap
