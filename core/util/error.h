#pragma once
// The one exception type the library throws for bad input and failed I/O.
//
// Messages are written for the person at the command line: they name the file, the line or the marker, say what is
// wrong and, where there is one, what to do about it. The CLI prints `what()` and exits non-zero; the studio shows it
// in a dialog. Programming errors (broken invariants) use assert, not this.

#include <stdexcept>
#include <string>

namespace blendmap::core {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Thrown from inside a solve when the caller's visitor or cancellation flag asked it to stop.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace blendmap::core
