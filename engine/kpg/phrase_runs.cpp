#include "engine/kpg/phrase_runs.h"

namespace kpe {

std::vector<FrameRange> phrase_runs(const KpSequence& seq, int column, int sign, int min_run) {
  std::vector<FrameRange> runs;
  for (int64_t f = 0; f < seq.frames;) {
    if (seq.at(f, column) != sign) { ++f; continue; }
    const int64_t first = f;
    while (f < seq.frames && seq.at(f, column) == sign) ++f;
    if (f - first >= min_run) runs.push_back({first, f - 1});
  }
  return runs;
}

}  // namespace kpe
