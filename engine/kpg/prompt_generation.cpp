#include "engine/kpg/prompt_generation.h"

#include <random>
#include <set>
#include <utility>

#include "engine/base/error.h"

namespace kpe {
namespace {

const Catalog& paper_catalog() { return Catalog::get(Profile::paper); }

template <typename Keep>
std::vector<int> columns_where(Keep keep) {
  std::vector<int> columns;
  for (int c = 0; c < paper_catalog().size(); ++c)
    if (keep(paper_catalog()[c].type)) columns.push_back(c);
  return columns;
}

// A uniform draw in [0, n) from the engine's raw 64-bit output (whose
// sequence the standard fixes), so a seed gives the same pairs with any
// standard library.
uint64_t draw_below(std::mt19937_64& rng, uint64_t n) {
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do x = rng(); while (x >= limit);
  return x % n;
}

void append_pair_block(std::vector<Prompt>& out, PromptCategory category, int pairs,
                       std::mt19937_64& rng) {
  const int n = paper_catalog().size();
  const long long possible = static_cast<long long>(n) * (n - 1) / 2;
  if (pairs < 0 || pairs > possible)
    throw Error("--pairs " + std::to_string(pairs) + ": must be 0.." + std::to_string(possible));
  std::set<std::pair<int, int>> used;
  while (static_cast<int>(used.size()) < pairs) {
    const int a = static_cast<int>(draw_below(rng, n));
    const int b = static_cast<int>(draw_below(rng, n));
    if (a == b || !used.insert({std::min(a, b), std::max(a, b)}).second) continue;
    for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}})
      for (int sx : {1, -1})
        for (int sy : {1, -1}) out.push_back({category, {x, sx}, {y, sy}, 1});
  }
}

}  // namespace

std::vector<Prompt> single_prompts() {
  std::vector<Prompt> out;
  for (int c : columns_where([](PhraseType t) { return t != PhraseType::prpp && t != PhraseType::lop; }))
    for (int sign : {1, -1}) out.push_back({PromptCategory::single, {c, sign}, {}, 1});
  return out;
}

std::vector<Prompt> repeat_prompts() {
  std::vector<Prompt> out;
  for (int c : columns_where([](PhraseType t) {
         return t == PhraseType::pp || t == PhraseType::pdp || t == PhraseType::lap;
       }))
    for (int times : {2, 3})
      for (int sign : {1, -1}) out.push_back({PromptCategory::repeat, {c, sign}, {}, times});
  return out;
}

std::vector<Prompt> flip_prompts() {
  std::vector<Prompt> out;
  for (int c = 0; c < paper_catalog().size(); ++c)
    for (int sign : {1, -1}) out.push_back({PromptCategory::flip, {c, sign}, {}, 1});
  return out;
}

std::vector<Prompt> generate_prompts(const PromptGenerationOptions& options) {
  std::vector<Prompt> out;
  for (auto block : {single_prompts(), repeat_prompts(), flip_prompts()})
    out.insert(out.end(), block.begin(), block.end());
  std::mt19937_64 rng(options.seed);
  append_pair_block(out, PromptCategory::sequence, options.sequence_pairs, rng);
  append_pair_block(out, PromptCategory::simultaneous, options.simultaneous_pairs, rng);
  return out;
}

}  // namespace kpe
