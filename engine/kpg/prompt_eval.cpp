#include "engine/kpg/prompt_eval.h"

namespace kpe {
namespace {

std::vector<FrameRange> runs_of(const Clause& c, const KpSequence& seq, int min_run) {
  return phrase_runs(seq, c.column, c.sign, min_run);
}

// A run of the first sign ending at e, directly followed at e+1 by a run of
// the opposite sign, both at least m long, is exactly "i..i+m-1 first sign,
// i+m..i+2m-1 opposite" with i = e-m+1.
std::optional<FrameRange> flip_frames(const Clause& c, const KpSequence& seq, int m) {
  const std::vector<FrameRange> after = phrase_runs(seq, c.column, -c.sign, m);
  for (const FrameRange& run : runs_of(c, seq, m))
    for (const FrameRange& next : after)
      if (next.first == run.last + 1) return FrameRange{run.last - m + 1, run.last + m};
  return std::nullopt;
}

// The first run of A ends earliest, so it leaves the most room for B.
std::optional<FrameRange> sequence_frames(const Prompt& p, const KpSequence& seq, int m) {
  const std::vector<FrameRange> a = runs_of(p.first, seq, m);
  if (a.empty()) return std::nullopt;
  for (const FrameRange& b : runs_of(p.second, seq, m))
    if (b.first > a.front().last) return FrameRange{a.front().first, b.last};
  return std::nullopt;
}

std::optional<FrameRange> simultaneous_frames(const Prompt& p, const KpSequence& seq, int m) {
  for (int64_t f = 0; f < seq.frames;) {
    auto both = [&](int64_t g) {
      return seq.at(g, p.first.column) == p.first.sign && seq.at(g, p.second.column) == p.second.sign;
    };
    if (!both(f)) { ++f; continue; }
    const int64_t first = f;
    while (f < seq.frames && both(f)) ++f;
    if (f - first >= m) return FrameRange{first, f - 1};
  }
  return std::nullopt;
}

}  // namespace

std::optional<FrameRange> evaluate_prompt(const Prompt& prompt, const KpSequence& seq, int min_run) {
  switch (prompt.category) {
    case PromptCategory::single:
    case PromptCategory::repeat: {
      const std::vector<FrameRange> runs = runs_of(prompt.first, seq, min_run);
      if (static_cast<int>(runs.size()) < prompt.repetitions) return std::nullopt;
      return FrameRange{runs.front().first, runs[prompt.repetitions - 1].last};
    }
    case PromptCategory::flip: return flip_frames(prompt.first, seq, min_run);
    case PromptCategory::sequence: return sequence_frames(prompt, seq, min_run);
    case PromptCategory::simultaneous: return simultaneous_frames(prompt, seq, min_run);
  }
  return std::nullopt;
}

}  // namespace kpe
