#include "host/find/find_run.h"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/kpg/run_matching.h"
#include "host/find/column_runs.h"
#include "host/find/run_index.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

using RunLists = std::vector<std::vector<AmplitudeRun>>;

// The query over one sequence at a time: its clauses' runs are judged by
// the criterion (with the sequence's height and intensity) and the
// counting ones matched.
class SequenceMatcher {
 public:
  SequenceMatcher(const PhraseQuery& query, const FindRequest& request, const FindInputHeader& header,
                  FindResult& result)
      : query_(query), request_(request), header_(header), result_(result) {
    const Catalog& catalog = Catalog::get(header.profile);
    for (const Clause& c : query.clauses) types_.push_back(catalog[c.column].type);
  }
  bool full() const { return static_cast<int64_t>(result_.matches.size()) >= request_.limit; }

  // `runs[i]`: the runs of clause i's list in sequence `n`, consumed.
  void match(int64_t n, RunLists& runs, const SequenceRunFacts& facts) {
    if (full()) return;
    const CriterionSettings& s = request_.settings;
    const PerType minimum = min_amplitudes(s, facts.height);
    for (size_t i = 0; i < runs.size(); ++i)
      std::erase_if(runs[i], [&](const AmplitudeRun& r) { return !run_counts(r, types_[i], s, minimum, facts.intensity); });
    const int64_t left = request_.limit - static_cast<int64_t>(result_.matches.size());
    for (const QueryMatch& m : query_matches(query_, runs, s.min_run, left))
      result_.matches.push_back({header_.names[n], m.frames, m.frames.first / header_.fps,
                                 (m.frames.last + 1) / header_.fps, m.amplitude});
  }

 private:
  const PhraseQuery& query_;
  const FindRequest& request_;
  const FindInputHeader& header_;
  FindResult& result_;
  std::vector<PhraseType> types_;
};

// The list each clause is matched over: a relation's runs at its margin
// unless the criterion is sign.
std::vector<RunListKey> clause_lists(const PhraseQuery& query, const Catalog& catalog, Criterion criterion) {
  std::vector<RunListKey> keys;
  for (const Clause& c : query.clauses)
    keys.push_back({c.column, criterion != Criterion::sign && !is_differenced(catalog[c.column].type)});
  return keys;
}

// What the index cannot answer: runs shorter than it keeps, a relation's
// margin other than its default.
bool index_answers(const std::vector<RunListKey>& keys, const Catalog& catalog, const CriterionSettings& s) {
  if (s.min_run < kIndexMinRun) return false;
  for (const RunListKey& k : keys)
    if (k.at_margin && s.min_amplitude[static_cast<int>(catalog[k.column].type)]) return false;
  return true;
}

// Every frame of the input read for the query's lists (and, under
// adaptive, every class list of their types, for the intensity).
void scan(const FindInput& input, const std::vector<RunListKey>& keys, const FindRequest& request,
          SequenceMatcher& matcher) {
  const FindInputHeader& h = input.header();
  std::vector<RunListKey> tracked = keys;
  if (request.settings.criterion == Criterion::adaptive) {
    const Catalog& catalog = Catalog::get(h.profile);
    for (const RunListKey& k : keys)
      for (int c = 0; c < catalog.size(); ++c)
        if (catalog[c].type == catalog[k.column].type && is_differenced(catalog[c].type)) tracked.push_back({c, false});
  }
  RunLists current(keys.size());
  ColumnRunCollector collector(
      tracked, h, request.settings, request.settings.min_run,
      [&](size_t list, int64_t, const AmplitudeRun& r) {
        // Rounded as the index stores them, so both paths judge alike.
        if (list < keys.size()) current[list].push_back({r.sign, r.frames, static_cast<float>(r.amplitude)});
      },
      [&](int64_t n, const SequenceRunFacts& facts) {
        matcher.match(n, current, facts);
        for (auto& runs : current) runs.clear();
      });
  // Thrown to stop reading once --limit matches are found.
  struct Enough {};
  int64_t total = 0;
  for (int64_t n : h.lengths) total += n;
  Progress progress("scanning", total, /*quiet=*/false, "frames");
  try {
    input.read([&](const FindPiece& piece) {
      if (matcher.full()) throw Enough{};
      collector.add(piece);
      progress.advance(piece.frames);
    });
  } catch (const Enough&) {
  }
  progress.finish();
}

// The query's lists from the index, sequence by sequence; false when a
// slice is damaged.
bool from_index(const RunIndex& index, const std::vector<RunListKey>& keys, SequenceMatcher& matcher) {
  std::vector<std::vector<IndexedRun>> lists;
  for (const RunListKey& k : keys) {
    auto runs = index.runs(k);
    if (!runs) return false;
    lists.push_back(std::move(*runs));
  }
  std::vector<size_t> at(lists.size(), 0);
  RunLists current(lists.size());
  while (!matcher.full()) {
    uint64_t n = UINT64_MAX;
    for (size_t k = 0; k < lists.size(); ++k)
      if (at[k] < lists[k].size()) n = std::min<uint64_t>(n, lists[k][at[k]].sequence);
    if (n == UINT64_MAX) break;
    if (n >= index.facts().size()) return false;
    for (size_t k = 0; k < lists.size(); ++k) {
      current[k].clear();
      for (; at[k] < lists[k].size() && lists[k][at[k]].sequence == n; ++at[k]) current[k].push_back(lists[k][at[k]].run());
    }
    matcher.match(static_cast<int64_t>(n), current, index.facts()[n]);
  }
  return true;
}

}  // namespace

FindResult run_find(const FindRequest& request) {
  CriterionSettings settings = request.settings;
  if (settings.min_run < 1) throw Error("--min-run " + std::to_string(settings.min_run) + ": must be at least 1");
  if (request.limit < 1) throw Error("--limit " + std::to_string(request.limit) + ": must be at least 1");
  const FindInput input(request.input);
  const FindInputHeader& h = input.header();
  const Catalog& catalog = Catalog::get(h.profile);
  const PhraseQuery query = parse_query(request.query, PromptParser(catalog));
  FindResult result;
  if (!h.with_indicators && settings.criterion != Criterion::sign) {
    result.note = request.input.input + " has no /indicators, so its runs have no amplitude: judged by their sign " +
                  "alone (--criterion sign; `kpe extract --indicators` writes them)";
    settings.criterion = Criterion::sign;
  }
  result.criterion = settings.criterion;
  FindRequest effective = request;
  effective.settings = settings;
  SequenceMatcher matcher(query, effective, h, result);
  const std::vector<RunListKey> keys = clause_lists(query, catalog, settings.criterion);
  if (!request.use_index || !index_answers(keys, catalog, settings)) {
    scan(input, keys, effective, matcher);
    return result;
  }
  const std::string path = run_index_path(request.input.input);
  const RunIndexSettings index_settings{h.profile, h.threshold, h.with_indicators};
  const int64_t sequences = static_cast<int64_t>(h.names.size());
  // A missing, stale or damaged index is built (again) once.
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::optional<RunIndex> index = RunIndex::open(path, request.input.input, index_settings, sequences);
    if (!index) {
      try {
        RunIndex::build(input, path, request.input.memory_budget);
      } catch (const OutputError& e) {
        result.note += (result.note.empty() ? "" : "; ") + std::string(e.what()) + "; scanned the input instead";
        scan(input, keys, effective, matcher);
        return result;
      }
      result.index_built = true;
      index = RunIndex::open(path, request.input.input, index_settings, sequences);
      if (!index) throw Error(path + ": the run index just written does not read back");
    }
    if (from_index(*index, keys, matcher)) {
      result.index_path = path;
      return result;
    }
    result.matches.clear();
    std::remove(path.c_str());
  }
  throw Error(path + ": the run index just written is damaged");
}

// One match a line, so that a long answer can be read line by line.
std::string find_json(const FindResult& result) {
  std::string out = "[";
  for (size_t i = 0; i < result.matches.size(); ++i) {
    const FindMatch& m = result.matches[i];
    const nlohmann::ordered_json match = {{"name", m.name},
                                          {"first", m.frames.first},
                                          {"last", m.frames.last},
                                          {"seconds", {m.start_seconds, m.end_seconds}},
                                          {"amplitude", m.amplitude}};
    out += (i ? ",\n " : "\n ") + match.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return out + (result.matches.empty() ? "]\n" : "\n]\n");
}

std::string find_text(const FindResult& result) {
  std::string out;
  char line[160];
  for (const FindMatch& m : result.matches) {
    std::snprintf(line, sizeof line, "  frames %lld-%lld (%.2f-%.2f s)  amplitude %.4g\n",
                  static_cast<long long>(m.frames.first), static_cast<long long>(m.frames.last), m.start_seconds,
                  m.end_seconds, m.amplitude);
    out += one_line(m.name) + line;
  }
  return out;
}

}  // namespace kpe
