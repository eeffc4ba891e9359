// Bearer tokens. A token is shown once when created; the store keeps only its SHA-256. Requests
// are authenticated by hashing the presented token and comparing it, in constant time, with the
// hash of every active token (so timing tells nothing about how close a guess was).
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "api/api_types.h"
#include "mapstore/types.h"

namespace cleanmap::mapstore {
class MapStore;
class TokenWatch;
}  // namespace cleanmap::mapstore

namespace cleanmap::api {

// `cm_` and 43 base64url characters of 32 random bytes from the OS's CSPRNG.
std::string GenerateToken();
// 32 raw bytes.
std::string HashToken(const std::string& token);

// Creates a token, stores its hash and returns the token itself (to be printed once). `robot`
// and `sites` scope it (mapstore::TokenRecord); empty: any robot, every site.
std::string IssueToken(mapstore::MapStore& store, const std::string& name, Role role,
                       const std::string& robot = "", const std::vector<std::string>& sites = {});

class TokenAuthenticator {
 public:
  explicit TokenAuthenticator(mapstore::MapStore& store);
  ~TokenAuthenticator();
  // The token's principal, or nullopt if it is unknown or revoked. A token created or revoked
  // by any process (the CLI) counts from the next request on.
  std::optional<Principal> Authenticate(const std::string& token);

 private:
  void ReloadLocked();

  mapstore::MapStore& store_;
  // Null for a store without a file of its own (":memory:"): the list is then re-read on age.
  std::unique_ptr<mapstore::TokenWatch> watch_;
  std::mutex mutex_;
  std::vector<mapstore::TokenRecord> active_;
  std::chrono::steady_clock::time_point loaded_at_{};
  bool loaded_ = false;
};

}  // namespace cleanmap::api
