#include "engine/kpg/prompt.h"

namespace kpe {

std::string_view category_id(PromptCategory c) {
  constexpr std::string_view ids[] = {"single", "repeat", "flip", "sequence", "simultaneous"};
  return ids[static_cast<int>(c)];
}

std::string prompt_text(const Prompt& prompt, const Catalog& catalog, FlipWording wording) {
  const std::string a = catalog[prompt.first.column].text(prompt.first.sign);
  switch (prompt.category) {
    case PromptCategory::single: return a;
    case PromptCategory::repeat: return a + (prompt.repetitions == 2 ? " twice" : " three times");
    case PromptCategory::flip: return catalog[prompt.first.column].flip_text(prompt.first.sign, wording);
    case PromptCategory::sequence:
      return a + " then " + catalog[prompt.second.column].text(prompt.second.sign);
    case PromptCategory::simultaneous:
      return a + ". Simultaneously, " + catalog[prompt.second.column].text(prompt.second.sign);
  }
  return a;
}

}  // namespace kpe
