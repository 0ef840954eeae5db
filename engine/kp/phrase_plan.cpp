#include "engine/kp/phrase_plan.h"

namespace kpe {

PhrasePlan make_phrase_plan(const Catalog& catalog, std::span<const uint8_t> available) {
  PhrasePlan plan;
  for (int c = 0; c < catalog.size(); ++c) {
    if (!available.empty() && !available[c]) continue;
    const Phrase& p = catalog[c];
    const PlanEntry e{c, static_cast<int>(p.a), static_cast<int>(p.b), static_cast<int>(p.axis),
                      static_cast<int>(p.limb)};
    switch (p.type) {
      case PhraseType::pp: plan.pp.push_back(e); break;
      case PhraseType::pdp: plan.pdp.push_back(e); break;
      case PhraseType::prpp:
      case PhraseType::lop: plan.relative.push_back(e); break;
      case PhraseType::lap: plan.lap.push_back(e); break;
      case PhraseType::gvp: plan.gvp.push_back(e); break;
    }
  }
  return plan;
}

}  // namespace kpe
