#include "host/hdf5/same_file.h"

#include <sys/stat.h>

#include <filesystem>
#include <system_error>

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

bool same_path(const std::string& a, const std::string& b) {
  if (same_file(a, b)) return true;
  std::error_code ea, eb;
  const std::filesystem::path pa = std::filesystem::weakly_canonical(a, ea);
  const std::filesystem::path pb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

void check_distinct_outputs(std::span<const std::pair<std::string, std::string>> outputs) {
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t j = i + 1; j < outputs.size(); ++j)
      if (!outputs[i].second.empty() && !outputs[j].second.empty() && same_path(outputs[i].second, outputs[j].second))
        throw Error(outputs[j].first + " " + outputs[j].second + ": is also the output of " + outputs[i].first + " (" +
                    outputs[i].second + "); each output needs a file of its own");
}

}  // namespace kpe
