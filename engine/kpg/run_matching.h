// Where a query holds, over the runs that count (amplitude_criterion.h) of
// its clauses' columns: every occurrence, in time order, each with the
// smallest amplitude of the runs it is made of. With the sign criterion the
// first occurrence is exactly evaluate_prompt's (prompt_eval.h).
//   single        each counting run
//   repeat N      each N consecutive counting runs, taken greedily from the
//                 start without overlap (runs 1..N, N+1..2N, ...)
//   flip          each counting run of the first sign directly followed
//                 (next frame) by a counting run of the opposite sign: the
//                 frames from the first run's last min_run frames to the
//                 second's first min_run, as evaluate_prompt reports them
//   sequence      A's earliest counting run, then the earliest counting run
//                 of B that starts after it ends; again after that B's end
//   simultaneous  each maximal stretch of >= min_run frames inside a
//                 counting run of every clause at once
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/kpg/phrase_query.h"
#include "engine/kpg/run_amplitude.h"

namespace kpe {

struct QueryMatch {
  FrameRange frames;
  double amplitude = 0.0;  // the smallest of its runs'
  bool operator==(const QueryMatch&) const = default;
};

// `runs[i]`: the counting runs of the column of query.clauses[i], of both
// signs, in time order (so a flip sees the run that follows). At most
// `limit` matches, the earliest.
std::vector<QueryMatch> query_matches(const PhraseQuery& query, std::span<const std::vector<AmplitudeRun>> runs,
                                      int min_run, int64_t limit = INT64_MAX);

}  // namespace kpe
