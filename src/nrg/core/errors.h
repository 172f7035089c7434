// Typed exceptions thrown by the nrg library at the entry where a precondition fails.
// Only the CLI catches them: InvalidInputError (and its TopologyError subclass) and IoError mean
// bad input (exit code 2); SolverError and anything else mean an internal failure (exit code 1).
#pragma once

#include <stdexcept>
#include <string>

namespace nrg {

/// Base class of every error nrg throws on purpose. The message is meant for the user.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input violates a precondition: a malformed file, NaN coordinates, bad ids, bad options.
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// The input mesh has a topology the algorithm cannot handle: non-manifold or non-orientable.
class TopologyError : public InvalidInputError {
 public:
  using InvalidInputError::InvalidInputError;
};

/// A file cannot be opened, read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A numerical solver (eigensolver, LP, ICP) failed or returned an unusable answer.
class SolverError : public Error {
 public:
  using Error::Error;
};

}  // namespace nrg
