// The runs of some columns of an input, collected piece by piece: what the
// run index stores for every column, and what a query the index cannot
// answer scans the input for.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/kpg/amplitude_criterion.h"
#include "host/find/find_input.h"

namespace kpe {

// The runs of one column: its KP classes' (every criterion for the
// differenced types, sign for all) or, for a relation, those of the
// indicator at the sequence's minimum margin (relation_margin under the
// amplitude criterion of `margins`).
struct RunListKey {
  int column = 0;
  bool at_margin = false;
  bool operator==(const RunListKey&) const = default;
};

// What a sequence's runs are judged with besides themselves.
struct SequenceRunFacts {
  double height = kReferenceHeight;
  // Per type, the largest amplitude of any run of a differenced column in
  // the sequence (any length, its classes' runs): adaptive's intensity.
  // Filled only for the types of the tracked differenced lists.
  PerType intensity{};
};

// Runs of at least `min_length` frames are handed to `run(list, sequence,
// run)` as they end, in time order within a list; `done(sequence, facts)`
// after a sequence's last piece. Without indicators the amplitudes are 0
// and no list may be at_margin.
class ColumnRunCollector {
 public:
  using RunSink = std::function<void(size_t list, int64_t sequence, const AmplitudeRun& run)>;
  using DoneSink = std::function<void(int64_t sequence, const SequenceRunFacts& facts)>;
  ColumnRunCollector(std::vector<RunListKey> lists, const FindInputHeader& header, CriterionSettings margins,
                     int min_length, RunSink run, DoneSink done);
  void add(const FindPiece& piece);

 private:
  void start(const FindPiece& piece);
  void ended(size_t list, int64_t sequence, AmplitudeRun run);

  std::vector<RunListKey> lists_;
  std::vector<PhraseType> types_;
  const FindInputHeader& header_;
  CriterionSettings margins_;
  int min_length_;
  RunSink run_;
  DoneSink done_;
  std::vector<AmplitudeRunTracker> trackers_;
  SequenceRunFacts facts_;
};

// Every column's class runs, and every relation's at its margin: the lists
// of the run index (at_margin lists only with indicators).
std::vector<RunListKey> all_run_lists(const Catalog& catalog, bool with_indicators);

}  // namespace kpe
