#pragma once
/// Errors in what a user gave us (a file, an option): thrown at the edges, never in the 1 kHz path.
#include <stdexcept>
#include <string>

namespace sh {

/// A problem with user input. what() is one line naming the file, line or key, and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sh
