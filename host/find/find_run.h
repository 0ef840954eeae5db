// kpe find: where a query (phrase_query.h) holds in a KP file or a motion
// corpus, under a criterion (amplitude_criterion.h), answered from the run
// index (run_index.h) when it can be, else by scanning the input.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/phrase_runs.h"
#include "host/find/find_input.h"

namespace kpe {

struct FindRequest {
  FindInputOptions input;
  std::string query;
  CriterionSettings settings{Criterion::amplitude};  // people read find's answers
  int64_t limit = INT64_MAX;
  bool use_index = true;  // false: scan, neither read nor write an index
};

struct FindMatch {
  std::string name;  // the sequence's
  FrameRange frames;
  double start_seconds = 0.0, end_seconds = 0.0;  // first / fps, (last + 1) / fps
  double amplitude = 0.0;  // the smallest of its runs'
};

struct FindResult {
  std::vector<FindMatch> matches;  // in sequence order, then time order; at most limit
  Criterion criterion = Criterion::amplitude;  // the one applied (sign without indicators)
  std::string note;  // one line for stderr, or empty ("FILE has no /indicators: ...")
  std::string index_path;  // the index read (empty: the input was scanned)
  bool index_built = false;  // this query built it
};

// Errors (one line each, before any match is returned): the query
// ("not a query: ...", an unknown phrase with the closest ids), a file that
// is neither a KP file nor a motion corpus, --min-run below 1, --limit
// below 1, and the readers' own.
FindResult run_find(const FindRequest& request);

// The JSON of `kpe find --json`: a list of {"name", "first", "last",
// "seconds": [start, end], "amplitude"}.
std::string find_json(const FindResult& result);
// The text of `kpe find`: a line per match, "NAME  frames FIRST-LAST
// (START-END s)  amplitude A".
std::string find_text(const FindResult& result);

}  // namespace kpe
