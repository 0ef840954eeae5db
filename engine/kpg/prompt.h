// A Kinematic Prompt Generation (KPG) prompt as a structured target: its
// category, the clauses (phrase column and sign) it names and, for repeats,
// how many runs it asks for. Text forms come from the catalog
// (Phrase::text, Phrase::flip_text), so generation and parsing share them.
#pragma once

#include <string>
#include <string_view>

#include "engine/kp/catalog.h"

namespace kpe {

enum class PromptCategory { single, repeat, flip, sequence, simultaneous };
inline constexpr int kNumPromptCategories = 5;
std::string_view category_id(PromptCategory c);  // "single", "repeat", ...

struct Clause {
  int column = 0;  // catalog column
  int sign = 1;    // +1 or -1
  bool operator==(const Clause&) const = default;
};

struct Prompt {
  PromptCategory category = PromptCategory::single;
  Clause first;
  Clause second;        // sequence and simultaneous only: B of "A then B"
  int repetitions = 1;  // repeat: 2 ("twice") or 3 ("three times")
  bool operator==(const Prompt&) const = default;

  bool is_pair() const {
    return category == PromptCategory::sequence || category == PromptCategory::simultaneous;
  }
};

// The prompt's text as kpg.txt words it (FlipWording::fixed completes the
// release's "towards Y then away from" flips).
std::string prompt_text(const Prompt& prompt, const Catalog& catalog,
                        FlipWording wording = FlipWording::release);

}  // namespace kpe
