#include "engine/kpg/activity.h"

namespace kpe {

double motion_activity(const KpSequence& seq, const Catalog& catalog,
                       std::span<const uint8_t> available, int min_run) {
  int dynamic = 0, active = 0;
  for (int c = 0; c < catalog.size(); ++c) {
    const PhraseType t = catalog[c].type;
    if (t == PhraseType::prpp || t == PhraseType::lop) continue;
    if (!available.empty() && !available[c]) continue;
    ++dynamic;
    active += !phrase_runs(seq, c, 1, min_run).empty() || !phrase_runs(seq, c, -1, min_run).empty();
  }
  return dynamic == 0 ? 0.0 : static_cast<double>(active) / dynamic;
}

}  // namespace kpe
