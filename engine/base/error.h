// One error type for the whole engine: a one-line message that names the
// file, the item (sequence, dataset, joint) and the problem. Commands print it
// and exit non-zero; nothing catches it silently.
//
// Its category tells a loop over many files what to do:
//   InputError   bad input: this file is unusable; a bulk run lists it and goes on
//   OutputError  the output cannot be written: stop
//   DeviceError  the compute device failed: stop, or fall back where the user allowed it
// A plain Error is a usage error (bad arguments): stop.
#pragma once

#include <stdexcept>
#include <string>

namespace kpe {

enum class ErrorCategory { usage, input, output, device };

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ErrorCategory category = ErrorCategory::usage)
      : std::runtime_error(message), category_(category) {}
  ErrorCategory category() const { return category_; }

 private:
  ErrorCategory category_;
};

class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message, ErrorCategory::input) {}
};

class OutputError : public Error {
 public:
  explicit OutputError(const std::string& message) : Error(message, ErrorCategory::output) {}
};

class DeviceError : public Error {
 public:
  explicit DeviceError(const std::string& message) : Error(message, ErrorCategory::device) {}
};

}  // namespace kpe
