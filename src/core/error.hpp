#pragma once
// The three error tiers (docs/design.md#error-tiers):
//  - debug asserts (assert) for programming mistakes in hot code;
//  - NS_CHECK for invariants that must hold in release builds (throws InvariantError);
//  - InputError for bad user input (a study file, a mesh, a CLI value), with a location.
// Numerical trouble inside one trial (NaN, inverted element, solver failure) is a
// NumericalError: the runner catches it and records the trial as `diverged`.
#include <stdexcept>
#include <string>

namespace needlesteer {

/// Bad user input. `where` is "file:line:column" for YAML, a key path, or a file name.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

/// Numerical failure inside a simulation (a trial outcome, never a crashed study).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A broken internal invariant (a bug): always checked, also in release builds.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace needlesteer

#define NS_CHECK(cond, msg)                                                                                       \
  do {                                                                                                            \
    if (!(cond))                                                                                                  \
      throw ::needlesteer::InvariantError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": " + (msg)); \
  } while (0)
