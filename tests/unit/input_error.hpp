#pragma once
// The message of the InputError a call throws, "" if it throws none: tests check that a
// message starts with "<file>:<line>: " and names the key.

#include <string>

#include "peglab/core/errors.hpp"

namespace peglab::test {

inline std::string input_error_of(auto&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace peglab::test
