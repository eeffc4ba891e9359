#include "api/auth.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "mapstore/token_watch.h"

namespace cleanmap::api {
namespace {

constexpr auto kMaxAge = std::chrono::seconds(2);
constexpr auto kMinReloadGap = std::chrono::milliseconds(500);

std::string Base64Url(const unsigned char* data, size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out;
  uint32_t buffer = 0;
  int bits = 0;
  for (size_t k = 0; k < size; ++k) {
    buffer = (buffer << 8) | data[k];
    bits += 8;
    while (bits >= 6) {
      bits -= 6;
      out += kAlphabet[(buffer >> bits) & 63];
    }
  }
  if (bits > 0) out += kAlphabet[(buffer << (6 - bits)) & 63];
  return out;
}

}  // namespace

std::string GenerateToken() {
  unsigned char bytes[32];
  if (RAND_bytes(bytes, sizeof bytes) != 1)
    throw std::runtime_error("no random bytes from OpenSSL");
  return "cm_" + Base64Url(bytes, sizeof bytes);
}

std::string HashToken(const std::string& token) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_Digest(token.data(), token.size(), digest, &size, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed");
  }
  return std::string(reinterpret_cast<const char*>(digest), size);
}

std::string IssueToken(mapstore::MapStore& store, const std::string& name, Role role,
                       const std::string& robot, const std::vector<std::string>& sites) {
  const std::string token = GenerateToken();
  store.CreateToken({name, ToString(role), HashToken(token), 0.0, false, robot, sites});
  return token;
}

TokenAuthenticator::TokenAuthenticator(mapstore::MapStore& store) : store_(store) {
  const std::string& path = store.config().path;
  if (!path.empty() && path != ":memory:") watch_ = std::make_unique<mapstore::TokenWatch>(path);
}

TokenAuthenticator::~TokenAuthenticator() = default;

void TokenAuthenticator::ReloadLocked() {
  // Into a fresh list: if reading fails (a database restart), the tokens known so far stay, and
  // the next request reads again instead of refusing everyone until the next change.
  std::vector<mapstore::TokenRecord> active;
  try {
    for (auto& t : watch_ ? watch_->List() : store_.ListTokens()) {
      if (!t.revoked) active.push_back(std::move(t));
    }
  } catch (...) {
    if (watch_) watch_->Forget();
    throw;
  }
  active_ = std::move(active);
  loaded_at_ = std::chrono::steady_clock::now();
  loaded_ = true;
}

std::optional<Principal> TokenAuthenticator::Authenticate(const std::string& token) {
  if (token.empty() || token.size() > 256) return std::nullopt;
  const std::string hash = HashToken(token);
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (watch_ ? watch_->Changed() : !loaded_ || now - loaded_at_ > kMaxAge) ReloadLocked();
  auto find = [&]() -> std::optional<Principal> {
    std::optional<Principal> found;
    for (const auto& t : active_) {  // no early exit: every comparison costs the same
      if (t.hash.size() == hash.size() &&
          CRYPTO_memcmp(t.hash.data(), hash.data(), hash.size()) == 0) {
        found = Principal{t.name, ParseRole(t.role).value_or(Role::kViewer), t.robot, t.sites};
      }
    }
    return found;
  };
  auto principal = find();
  // Without a watch, a token created moments ago by the CLI: look again, but not more often than
  // twice a second.
  if (!principal && !watch_ && now - loaded_at_ > kMinReloadGap) {
    ReloadLocked();
    principal = find();
  }
  return principal;
}

}  // namespace cleanmap::api
