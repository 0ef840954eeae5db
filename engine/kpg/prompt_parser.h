// KPG prompt text -> structured target, by looking clauses up in the texts of
// a catalog (so prompts map onto that catalog's columns, whichever profile's
// column order it has).
#pragma once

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

// Every line of a prompt file, in order. Throws InputError "PATH line N: not a
// KPG prompt: 'TEXT'" for the first line that does not parse (an empty line
// included), "PATH: cannot read" when the file cannot be opened.
std::vector<Prompt> read_prompt_file(const std::string& path, const PromptParser& parser);
// The lines of a prompt file, as text (for reports).
std::vector<std::string> read_prompt_lines(const std::string& path);

}  // namespace kpe
