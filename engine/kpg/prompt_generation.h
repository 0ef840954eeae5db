// The KPG benchmark generated from the catalog, in the release's five blocks.
// single, repeat and flip are fully determined by the catalog (and equal the
// released kpg.txt lines 1-1528); the sequence and simultaneous pairs are
// sampled from a seed.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/kpg/prompt.h"

namespace kpe {

struct PromptGenerationOptions {
  uint64_t seed = 0;
  // Distinct unordered phrase pairs per block; each pair gives 8 prompts
  // (both signs of both phrases, both orders). The release has 391
  // sequence and 390 simultaneous pairs.
  int sequence_pairs = 391;
  int simultaneous_pairs = 390;
};

// Columns refer to the paper catalog (the release's column order). Throws
// kpe::Error when more pairs are asked for than exist.
std::vector<Prompt> generate_prompts(const PromptGenerationOptions& options);

// The catalog-determined blocks alone: single (PP, PDP, LAP, GVP, each
// sign), repeat (PP, PDP, LAP, each sign, twice then three times), flip
// (every phrase, each first sign), in column order.
std::vector<Prompt> single_prompts();
std::vector<Prompt> repeat_prompts();
std::vector<Prompt> flip_prompts();

}  // namespace kpe
