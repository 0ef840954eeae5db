// One error type for the whole engine: a one-line message that names the
// file, the item (sequence, dataset, joint) and the problem. Commands print it
// and exit non-zero; nothing catches it silently.
#pragma once

#include <stdexcept>
#include <string>

namespace kpe {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace kpe
