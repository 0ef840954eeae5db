#include "host/hdf5/same_file.h"

#include <sys/stat.h>

#include "engine/base/error.h"

namespace kpe {

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

void check_output_is_not_input(const std::string& output, std::span<const std::string> inputs) {
  for (const std::string& input : inputs)
    if (!input.empty() && same_file(output, input))
      throw OutputError(output + ": is the input " + input + "; kpe never writes over its input");
}

}  // namespace kpe
