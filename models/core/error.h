// Error types. Library code throws these for mistakes (bad options, malformed input) and returns
// a status for outcomes (a solver that did not converge). The CLI prints `what()` after
// "omnilrf: error: " on one line and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace omnilrf::core {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An options struct or key=value set that breaks a constraint; the message names the field, the
// value and the rule, e.g. "PsoOptions::swarm_size = 0; must be >= 2".
class InvalidOptions : public Error {
 public:
  using Error::Error;
};

// A caller passed data the function cannot accept (empty scan, NaN pose, size mismatch).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

// A file (or stream) is malformed or cannot be read. `what()` is "<file>:<line>: <problem>", or
// "<file>: <problem>" when no line applies (line == 0).
class DataError : public Error {
 public:
  DataError(std::string file, int line, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string problem_;
};

// Throws InvalidOptions("<owner>::<field> = <value>; must be <rule>") unless `ok`.
void RequireOption(bool ok, std::string_view owner, std::string_view field, double value,
                   std::string_view rule);

}  // namespace omnilrf::core
