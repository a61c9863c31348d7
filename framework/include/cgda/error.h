// Errors that reach a user: one exception type whose message says what was
// wrong and where (file, line, key or field, what was expected, what was found).
#pragma once

#include <stdexcept>
#include <string>

namespace cgda {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Always-on check of user input: throws cgda::Error(message) unless cond.
inline void require(bool cond, const std::string& message) {
  if (!cond) throw Error(message);
}

}  // namespace cgda
