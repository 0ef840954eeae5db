#include "host/find/column_runs.h"

#include <algorithm>
#include <cmath>

namespace kpe {

ColumnRunCollector::ColumnRunCollector(std::vector<RunListKey> lists, const FindInputHeader& header,
                                       CriterionSettings margins, int min_length, RunSink run, DoneSink done)
    : lists_(std::move(lists)),
      header_(header),
      margins_(std::move(margins)),
      min_length_(min_length),
      run_(std::move(run)),
      done_(std::move(done)) {
  margins_.criterion = Criterion::amplitude;
  const Catalog& catalog = Catalog::get(header.profile);
  for (const RunListKey& k : lists_) types_.push_back(catalog[k.column].type);
}

// A class list's tracker is fed an indicator rebuilt from the class (its
// sign, at least the threshold in size), so that its runs are exactly the
// KP classes' however the indicator rounds at the threshold; the size is
// the indicator's where it is larger, so the amplitudes are the runs'.
void ColumnRunCollector::start(const FindPiece& piece) {
  trackers_.clear();
  const PerType minimum = min_amplitudes(margins_, piece.height);
  for (size_t k = 0; k < lists_.size(); ++k) {
    const PhraseType type = types_[k];
    const double margin = lists_[k].at_margin && !is_differenced(type)
                              ? relation_margin(type, margins_, minimum, header_.threshold)
                              : header_.threshold;
    trackers_.emplace_back(type, margin);
  }
  facts_ = {piece.height, {}};
}

void ColumnRunCollector::ended(size_t list, int64_t sequence, AmplitudeRun run) {
  if (!header_.with_indicators) run.amplitude = 0.0;  // its sign alone is known
  if (!lists_[list].at_margin && is_differenced(types_[list])) {
    double& most = facts_.intensity[static_cast<int>(types_[list])];
    most = std::max(most, run.amplitude);
  }
  if (run.frames.length() >= min_length_) run_(list, sequence, run);
}

void ColumnRunCollector::add(const FindPiece& p) {
  if (p.first_frame == 0) start(p);
  // The threshold as a float no smaller than it (1e-4 rounds down).
  float threshold = static_cast<float>(header_.threshold);
  if (threshold < header_.threshold) threshold = std::nextafter(threshold, 1.0f);
  for (int64_t i = 0; i < p.frames; ++i) {
    const int8_t* kp = p.kp + i * kNumPhrases;
    const float* ind = p.indicators ? p.indicators + i * kNumPhrases : nullptr;
    const int64_t frame = p.first_frame + i;
    for (size_t k = 0; k < lists_.size(); ++k) {
      const int c = lists_[k].column;
      float indicator = ind ? ind[c] : 0.0f;
      if (!lists_[k].at_margin && !is_differenced(types_[k]))
        indicator = kp[c] == 0 ? 0.0f : static_cast<float>(kp[c]) * std::max(std::fabs(indicator), threshold);
      if (const auto run = trackers_[k].feed(frame, kp[c], indicator)) ended(k, p.sequence, *run);
    }
  }
  if (!p.last) return;
  const int64_t frames = p.first_frame + p.frames;
  for (size_t k = 0; k < lists_.size(); ++k)
    if (const auto run = trackers_[k].finish(frames)) ended(k, p.sequence, *run);
  done_(p.sequence, facts_);
}

std::vector<RunListKey> all_run_lists(const Catalog& catalog, bool with_indicators) {
  std::vector<RunListKey> lists;
  for (int c = 0; c < catalog.size(); ++c) lists.push_back({c, false});
  if (with_indicators)
    for (int c = 0; c < catalog.size(); ++c)
      if (!is_differenced(catalog[c].type)) lists.push_back({c, true});
  return lists;
}

}  // namespace kpe
