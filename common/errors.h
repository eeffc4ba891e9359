// Error types shared by every library (perception, mapstore, api, server): each says what was
// wrong in words a user can act on. The API maps them onto HTTP
// statuses (InvalidInput -> 400/422, NotFound -> 404, Conflict -> 409); the CLI prints them.
#pragma once

#include <stdexcept>
#include <string>

namespace cleanmap {

// The caller supplied something malformed or out of range.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A named site, mission, zone or slot does not exist.
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The request is well formed but contradicts stored state (e.g. a site id that exists).
class Conflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The database failed (disk full, corrupt file, I/O error). Nothing of the failed call is stored.
class StorageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A detector's model cannot be loaded (missing or broken model files): the server cannot do
// what needs it, through no fault of the caller.
class ModelUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cleanmap
