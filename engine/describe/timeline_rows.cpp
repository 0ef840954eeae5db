#include "engine/describe/timeline_rows.h"

#include <algorithm>

#include "engine/kpg/run_amplitude.h"

namespace kpe {
namespace {

bool has_run(const KpTimeline& timeline, int column, int min_run) {
  if (min_run <= 0) return true;
  const std::vector<ValueRun>& runs = timeline.columns[column];
  return std::any_of(runs.begin(), runs.end(), [&](const ValueRun& r) { return r.frames.length() >= min_run; });
}

}  // namespace

std::vector<TimelineRowGroup> timeline_rows(std::span<const KpTimeline* const> timelines, const Catalog& catalog,
                                            std::span<const uint8_t> available, int min_run) {
  std::vector<TimelineRowGroup> all(kNumPhraseTypes);
  for (int t = 0; t < kNumPhraseTypes; ++t) all[t].type = static_cast<PhraseType>(t);
  for (int c = 0; c < catalog.size(); ++c) {
    if (!available.empty() && !available[c]) continue;
    if (std::any_of(timelines.begin(), timelines.end(), [&](const KpTimeline* t) { return has_run(*t, c, min_run); }))
      all[static_cast<int>(catalog[c].type)].columns.push_back(c);
  }
  std::vector<TimelineRowGroup> groups;
  for (TimelineRowGroup& g : all)
    if (!g.columns.empty()) groups.push_back(std::move(g));
  return groups;
}

void order_rows(std::vector<TimelineRowGroup>& groups, std::span<const double> key) {
  for (TimelineRowGroup& g : groups)
    std::stable_sort(g.columns.begin(), g.columns.end(), [&](int a, int b) { return key[a] > key[b]; });
}

std::vector<double> largest_run_amplitudes(const KpSequence& seq, const float* indicators, const Catalog& catalog,
                                           int min_run) {
  std::vector<double> key(kNumPhrases, 0.0);
  for (int c = 0; c < catalog.size(); ++c) {
    AmplitudeRunTracker runs(catalog[c].type, 0.0);
    const auto keep = [&](const std::optional<AmplitudeRun>& run) {
      if (run && run->frames.length() >= min_run) key[c] = std::max(key[c], run->amplitude);
    };
    for (int64_t f = 0; f < seq.frames; ++f) keep(runs.feed(f, seq.at(f, c), indicators[f * kNumPhrases + c]));
    keep(runs.finish(seq.frames));
  }
  return key;
}

}  // namespace kpe
