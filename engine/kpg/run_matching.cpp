#include "engine/kpg/run_matching.h"

#include <algorithm>

namespace kpe {
namespace {

// The runs of `clause`'s sign among its column's.
std::vector<const AmplitudeRun*> of_sign(const std::vector<AmplitudeRun>& runs, int sign) {
  std::vector<const AmplitudeRun*> out;
  for (const AmplitudeRun& r : runs)
    if (r.sign == sign) out.push_back(&r);
  return out;
}

class Matches {
 public:
  explicit Matches(int64_t limit) : limit_(limit) {}
  bool full() const { return static_cast<int64_t>(out_.size()) >= limit_; }
  void add(FrameRange frames, double amplitude) { out_.push_back({frames, amplitude}); }
  std::vector<QueryMatch> take() { return std::move(out_); }

 private:
  int64_t limit_;
  std::vector<QueryMatch> out_;
};

void repeats(const std::vector<const AmplitudeRun*>& runs, int n, Matches& out) {
  for (size_t i = 0; i + n <= runs.size() && !out.full(); i += n) {
    double amplitude = runs[i]->amplitude;
    for (int k = 1; k < n; ++k) amplitude = std::min(amplitude, runs[i + k]->amplitude);
    out.add({runs[i]->frames.first, runs[i + n - 1]->frames.last}, amplitude);
  }
}

// Same-column runs are disjoint, so a counting run that ends the frame
// before another is the one listed just before it.
void flips(const std::vector<AmplitudeRun>& runs, int sign, int min_run, Matches& out) {
  for (size_t j = 1; j < runs.size() && !out.full(); ++j) {
    const AmplitudeRun& a = runs[j - 1];
    const AmplitudeRun& b = runs[j];
    if (a.sign == sign && b.sign == -sign && b.frames.first == a.frames.last + 1)
      out.add({a.frames.last - min_run + 1, a.frames.last + min_run}, std::min(a.amplitude, b.amplitude));
  }
}

void sequences(const std::vector<const AmplitudeRun*>& a, const std::vector<const AmplitudeRun*>& b, Matches& out) {
  int64_t after = -1;  // the last frame of the match before
  size_t i = 0, j = 0;
  while (!out.full()) {
    while (i < a.size() && a[i]->frames.first <= after) ++i;
    if (i == a.size()) return;
    while (j < b.size() && b[j]->frames.first <= a[i]->frames.last) ++j;
    if (j == b.size()) return;
    out.add({a[i]->frames.first, b[j]->frames.last}, std::min(a[i]->amplitude, b[j]->amplitude));
    after = b[j]->frames.last;
  }
}

// Same-sign runs of a column are never adjacent (runs are maximal), so the
// intersection of one run of each clause is a maximal stretch on which all
// hold, and every such stretch is one; advancing the run that ends first
// visits them in time order.
void conjunctions(const std::vector<std::vector<const AmplitudeRun*>>& lists, int min_run, Matches& out) {
  std::vector<size_t> at(lists.size(), 0);
  while (!out.full()) {
    int64_t first = 0, last = INT64_MAX;
    double amplitude = 0.0;
    for (size_t k = 0; k < lists.size(); ++k) {
      if (at[k] == lists[k].size()) return;
      const AmplitudeRun& r = *lists[k][at[k]];
      first = std::max(first, r.frames.first);
      last = std::min(last, r.frames.last);
      amplitude = k == 0 ? r.amplitude : std::min(amplitude, r.amplitude);
    }
    if (last - first + 1 >= min_run) out.add({first, last}, amplitude);
    for (size_t k = 0; k < lists.size(); ++k)
      if (lists[k][at[k]]->frames.last == last) ++at[k];
  }
}

}  // namespace

std::vector<QueryMatch> query_matches(const PhraseQuery& query, std::span<const std::vector<AmplitudeRun>> runs,
                                      int min_run, int64_t limit) {
  Matches out(limit);
  const auto signed_runs = [&](size_t k) { return of_sign(runs[k], query.clauses[k].sign); };
  switch (query.category) {
    case PromptCategory::single: repeats(signed_runs(0), 1, out); break;
    case PromptCategory::repeat: repeats(signed_runs(0), query.repetitions, out); break;
    case PromptCategory::flip: flips(runs[0], query.clauses[0].sign, min_run, out); break;
    case PromptCategory::sequence: sequences(signed_runs(0), signed_runs(1), out); break;
    case PromptCategory::simultaneous: {
      std::vector<std::vector<const AmplitudeRun*>> lists;
      for (size_t k = 0; k < query.clauses.size(); ++k) lists.push_back(signed_runs(k));
      conjunctions(lists, min_run, out);
      break;
    }
  }
  return out.take();
}

}  // namespace kpe
