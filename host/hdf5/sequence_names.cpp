#include "host/hdf5/sequence_names.h"

#include <string_view>
#include <unordered_map>

#include "engine/base/corpus_text.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {

void check_sequence_names(const std::string& context, std::span<const std::string> names) {
  std::unordered_map<std::string_view, size_t> first_entry;
  first_entry.reserve(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    if (const std::string problem = corpus_text_problem(names[i]); !problem.empty())
      throw InputError(context + ": the name of sequence " + std::to_string(i) + " (" + shown_text(names[i]) +
                       ") " + problem);
    const auto [it, added] = first_entry.emplace(names[i], i);
    if (!added)
      throw InputError(context + ": sequence " + shown_text(names[i]) + " is there twice (entries " +
                       std::to_string(it->second) + " and " + std::to_string(i) + ")");
  }
}

}  // namespace kpe
