// A catalog regrouped by indicator type for the CPU extractor, which
// evaluates each type in its own loop: each entry keeps the KP column it
// fills. Unavailable columns are left out (they stay 0). (The shader
// generator walks the catalog in column order instead; the device masks
// unavailable columns.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/kp/catalog.h"

namespace kpe {

struct PlanEntry {
  int column;
  int a = -1, b = -1;  // joint indices (pp: a; pdp, prpp, lop: a, b)
  int axis = 0;        // 0 right, 1 forward, 2 up
  int limb = 0;        // lap
};

struct PhrasePlan {
  std::vector<PlanEntry> pp, pdp, relative, lap, gvp;  // relative = prpp and lop
};

// `available` is empty or has one entry per column (see check_settings).
PhrasePlan make_phrase_plan(const Catalog& catalog, std::span<const uint8_t> available);

}  // namespace kpe
