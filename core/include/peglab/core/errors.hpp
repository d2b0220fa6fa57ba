#pragma once
// Two kinds of failure, mapped to the command line's exit status:
// InputError (2) for bad usage or bad input, RunError (1) for a failure while running.
// Their destructors are defined in libpeglab_core.so, so that their type information lives
// there once and an exception thrown in a plugin is caught as the same type by the program.

#include <stdexcept>
#include <string>

namespace peglab {

/// Bad input: an unknown name, a missing or mistyped key, a value out of range.
/// The message names what was wrong (file, line and key when there is one).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  InputError(const InputError&) = default;
  InputError& operator=(const InputError&) = default;
  ~InputError() override;
};

/// Bad input about one named parameter (a list too short, two lists that must agree): a
/// caller that knows where the key was written (a file's line) names that place.
class ParamError : public InputError {
 public:
  ParamError(std::string key, const std::string& message)
      : InputError(message), key_(std::move(key)) {}
  ParamError(const ParamError&) = default;
  ParamError& operator=(const ParamError&) = default;
  ~ParamError() override;
  /// The parameter the message is about.
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// A failure while running (an engine refused a model, a file could not be written).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  RunError(const RunError&) = default;
  RunError& operator=(const RunError&) = default;
  ~RunError() override;
};

}  // namespace peglab
