// The one error type core functions throw: its message is written for a technician to act on.
#pragma once
#include <stdexcept>
#include <string>

namespace furrow {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Throws furrow::Error(message) when the condition does not hold; for input checks, not asserts.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

}  // namespace furrow
