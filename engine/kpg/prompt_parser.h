// KPG prompt text -> structured target, by looking clauses up in the texts of
// a catalog (so prompts map onto that catalog's columns, whichever profile's
// column order it has).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/kpg/prompt.h"

namespace kpe {

class PromptParser {
 public:
  explicit PromptParser(const Catalog& catalog);

  // Throws InputError "not a KPG prompt: 'TEXT'" for anything that is not
  // one of the five prompt forms over catalog phrases.
  Prompt parse(std::string_view text) const;

  const Catalog& catalog() const { return catalog_; }

 private:
  const Clause* clause(std::string_view text) const;

  const Catalog& catalog_;
  std::unordered_map<std::string, Clause> clauses_;  // "left wrist moves upwards"
  std::unordered_map<std::string, Prompt> flips_;    // both wordings
};

// The most a prompt file may hold: 256 MiB (the released kpg.txt is 554 KB).
inline constexpr uint64_t kMaxPromptFileBytes = uint64_t{256} << 20;

// The text of a prompt file, read within read_whole_file's bounds (a /proc
// file, one that blocks or one over kMaxPromptFileBytes is refused in one
// line naming it).
std::string read_prompt_text(const std::string& path);

// The lines of a prompt text, split as std::getline does, the '\r' of a CRLF
// line end dropped: how many there are, and the texts of the lines numbered
// `wanted` (0-based, ascending, each below the count), so that only those
// are held however many lines the file has.
int64_t count_prompt_lines(std::string_view text);
std::vector<std::string> prompt_lines_at(std::string_view text, std::span<const int64_t> wanted);

// Every line of a prompt file, in order. Throws InputError "PATH line N: not a
// KPG prompt: 'TEXT'" for the first line that does not parse (an empty line
// included), and read_prompt_text's errors.
std::vector<Prompt> read_prompt_file(const std::string& path, const PromptParser& parser);

}  // namespace kpe
