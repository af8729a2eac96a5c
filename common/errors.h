// Error types shared by every pavetwin module.
//
// InputError is what a user can fix: a bad file, key, value or option. Its message names the file,
// the field and the fix, and the command line maps it to exit code 1. Anything else that escapes is
// an internal error (exit code 2).
#pragma once

#include <stdexcept>
#include <string>

namespace pavetwin {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raised when a user interrupt (Ctrl-C) stopped long work after it saved what it could.
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pavetwin
