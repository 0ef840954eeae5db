// What `kpe find` searches for, and what KPG prompts are matched as under
// any criterion: a KPG prompt (single, repeat, flip, sequence, simultaneous)
// or a conjunction of phrases that hold at once.
// Query text, tried in order:
//   - a KPG prompt in any of kpg.txt's forms ("left wrist moves upwards
//     twice", "... then ...", "... . Simultaneously, ...")
//   - phrase names with a sign, joined by '&': "pp:left_wrist:ud+",
//     "pp:left_wrist:ud+ & lap:left_arm-" (one name: a single phrase; more:
//     all of them hold on the same >= min_run frames)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/kpg/prompt.h"
#include "engine/kpg/prompt_parser.h"

namespace kpe {

struct PhraseQuery {
  // single, repeat, flip, sequence; simultaneous for every conjunction
  // (a prompt's "A. Simultaneously, B" is the conjunction of two)
  PromptCategory category = PromptCategory::single;
  std::vector<Clause> clauses;  // 1 (single, repeat, flip), 2 (sequence), >= 2 (simultaneous)
  int repetitions = 1;
  bool operator==(const PhraseQuery&) const = default;
};

PhraseQuery query_of(const Prompt& prompt);

// Throws InputError "not a query: 'TEXT' (a KPG prompt, or phrase names such
// as pp:left_wrist:ud+ joined by '&')"; an unknown phrase name is named with
// the closest catalog ids (closest_names.h).
PhraseQuery parse_query(std::string_view text, const PromptParser& parser);

// "pp:left_wrist:ud+" of a clause.
std::string clause_name(const Clause& clause, const Catalog& catalog);

}  // namespace kpe
