#pragma once
// The one small exception hierarchy of fdaqc. Exceptions are for bad input and broken
// contracts; expected numerical outcomes (overlaps left, no convergence) are statuses in the
// result types (core/status.h), never exceptions.
#include <stdexcept>
#include <string>

namespace fdaqc {

/// Base of every fdaqc exception. what() is one line a user can act on: it names the file,
/// line, key path, specimen or landmark concerned.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration problem: unknown key, wrong type, value out of range, unknown plugin.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// Input data that violates a rule of docs/method.md §2 (too few points, zero area,
/// self-intersection, landmark outside the shape, ...), or a function called against its stated
/// preconditions.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A numerical routine that failed in a way no status can express (e.g. a factorisation of a
/// matrix that must be positive definite was not).
class SolverError : public Error {
 public:
  using Error::Error;
};

/// A file that cannot be read, parsed or written.
class IOError : public Error {
 public:
  using Error::Error;
};

}  // namespace fdaqc
