// Error types shared by every library (perception, mapstore, api, server): each says what was
// wrong in words a user can act on. The API maps them onto HTTP
// statuses (InvalidInput -> 400/422, NotFound -> 404, Conflict -> 409); the CLI prints them.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace cleanmap {

// What every error below shares: the words for a person, and optionally a kind, a short stable
// name of what went wrong ("mission-ended") that the API answers as its problem type, so a client
// can act on it without parsing the words. Empty when the class says enough.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what, std::string kind = "")
      : std::runtime_error(what), kind_(std::move(kind)) {}
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
};

// The caller supplied something malformed or out of range.
class InvalidInput : public Error {
 public:
  using Error::Error;
};

// A named site, mission, zone or slot does not exist.
class NotFound : public Error {
 public:
  using Error::Error;
};

// The request is well formed but contradicts stored state (e.g. a site id that exists).
class Conflict : public Error {
 public:
  using Error::Error;
};

// The database failed (disk full, corrupt file, I/O error). Nothing of the failed call is stored.
class StorageError : public Error {
 public:
  using Error::Error;
};

// A detector's model cannot be loaded (missing or broken model files): the server cannot do
// what needs it, through no fault of the caller.
class ModelUnavailable : public Error {
 public:
  using Error::Error;
};

// A recording (a ROS bag, a capture) cannot be read: truncated, unindexed or corrupt. A replay
// ends with nothing of the mission stored; unlike InvalidInput, which a replay reports for one
// frame and skips.
class UnreadableRecording : public Error {
 public:
  using Error::Error;
};

}  // namespace cleanmap
