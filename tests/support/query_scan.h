// A frame-level scan of a query (phrase_query.h), the independent answer
// that query matching is tested against: frame by frame, with the counting
// run through a frame found by an oracle that walks the frames out from it,
// never from a list of runs.
#pragma once

#include <algorithm>
#include <functional>
#include <optional>
#include <vector>

#include "engine/kpg/run_matching.h"

namespace kpe_test {

using kpe::Clause;
using kpe::FrameRange;
using kpe::PhraseQuery;
using kpe::PromptCategory;
using kpe::QueryMatch;

// The counting run of `clause` (its column, its sign) through frame f, with
// its amplitude, or nullopt where f is in none.
struct CountingRun {
  FrameRange frames;
  double amplitude = 0.0;
};
using RunOracle = std::function<std::optional<CountingRun>(int64_t f, const Clause& clause)>;

class QueryScan {
 public:
  QueryScan(int64_t frames, int min_run, RunOracle oracle) : frames_(frames), m_(min_run), oracle_(std::move(oracle)) {}

  std::vector<QueryMatch> matches(const PhraseQuery& q) const {
    std::vector<QueryMatch> out;
    const Clause& a = q.clauses[0];
    switch (q.category) {
      case PromptCategory::single:
      case PromptCategory::repeat: {
        std::vector<int64_t> starts_of_a;
        for (int64_t f = 0; f < frames_; ++f)
          if (starts(f, a)) starts_of_a.push_back(f);
        const size_t n = q.repetitions;
        for (size_t i = 0; i + n <= starts_of_a.size(); i += n) {
          double amp = 1e300;
          for (size_t k = i; k < i + n; ++k) amp = std::min(amp, amplitude(starts_of_a[k], a));
          out.push_back({{starts_of_a[i], end_of(starts_of_a[i + n - 1], a)}, amp});
        }
        return out;
      }
      // Frames i..i+m-1 in a counting run of the first sign that ends
      // there, and i+m..i+2m-1 in one of the other that starts there.
      case PromptCategory::flip: {
        const Clause back{a.column, -a.sign};
        for (int64_t i = 0; i + 2 * m_ <= frames_; ++i) {
          bool ok = !counts(i + m_, a) && !counts(i + m_ - 1, back);
          for (int64_t f = i; f < i + m_ && ok; ++f) ok = counts(f, a) && counts(f + m_, back);
          if (ok) out.push_back({{i, i + 2 * m_ - 1}, std::min(amplitude(i, a), amplitude(i + m_, back))});
        }
        return out;
      }
      case PromptCategory::sequence: {
        const Clause& b = q.clauses[1];
        for (int64_t after = -1;;) {
          int64_t f = after + 1;
          while (f < frames_ && !starts(f, a)) ++f;
          if (f >= frames_) return out;
          int64_t g = end_of(f, a) + 1;
          while (g < frames_ && !starts(g, b)) ++g;
          if (g >= frames_) return out;
          out.push_back({{f, end_of(g, b)}, std::min(amplitude(f, a), amplitude(g, b))});
          after = end_of(g, b);
        }
      }
      case PromptCategory::simultaneous: {
        const auto all = [&](int64_t f) {
          return std::all_of(q.clauses.begin(), q.clauses.end(), [&](const Clause& k) { return counts(f, k); });
        };
        for (int64_t f = 0; f < frames_;) {
          if (!all(f)) {
            ++f;
            continue;
          }
          int64_t e = f;
          while (e + 1 < frames_ && all(e + 1)) ++e;
          if (e - f + 1 >= m_) {
            double amp = 1e300;
            for (const Clause& k : q.clauses) amp = std::min(amp, amplitude(f, k));
            out.push_back({{f, e}, amp});
          }
          f = e + 1;
        }
        return out;
      }
    }
    return out;
  }

 private:
  bool counts(int64_t f, const Clause& k) const { return f >= 0 && f < frames_ && oracle_(f, k).has_value(); }
  double amplitude(int64_t f, const Clause& k) const { return oracle_(f, k)->amplitude; }
  bool starts(int64_t f, const Clause& k) const { return counts(f, k) && !counts(f - 1, k); }
  int64_t end_of(int64_t f, const Clause& k) const {
    while (counts(f + 1, k)) ++f;
    return f;
  }

  int64_t frames_;
  int m_;
  RunOracle oracle_;
};

}  // namespace kpe_test
