#include "engine/kpg/prompt_eval.h"

namespace kpe {

PromptMatcher::PromptMatcher(const Prompt& prompt, int min_run) : prompt_(prompt), min_run_(min_run) {}

// Runs end in time order (ties, at one frame, in clause order), so the
// first match found is the earliest occurrence.
void PromptMatcher::clause_run(int clause, const ValueRun& run) {
  const Clause& c = clause == 0 ? prompt_.first : prompt_.second;
  const bool kept = run.value == c.sign && run.frames.length() >= min_run_;
  switch (prompt_.category) {
    case PromptCategory::single:
    case PromptCategory::repeat:
      if (!kept) return;
      if (runs_++ == 0) first_start_ = run.frames.first;
      if (runs_ == prompt_.repetitions) found_ = FrameRange{first_start_, run.frames.last};
      return;
    // A run of the first sign directly followed by a run of the opposite
    // sign, both at least m long, is exactly "i..i+m-1 first sign,
    // i+m..i+2m-1 opposite" with i the first run's last frame - m + 1.
    case PromptCategory::flip:
      if (previous_ && previous_->value == c.sign && previous_->frames.length() >= min_run_ &&
          run.value == -c.sign && run.frames.length() >= min_run_)
        found_ = FrameRange{previous_->frames.last - min_run_ + 1, previous_->frames.last + min_run_};
      previous_ = run;
      return;
    // A's first run ends earliest, so it leaves the most room for B; a run
    // of B that ends before A's first does not start after it.
    case PromptCategory::sequence:
      if (!kept) return;
      if (clause == 0 && !a_) a_ = run.frames;
      else if (clause == 1 && a_ && run.frames.first > a_->last) found_ = FrameRange{a_->first, run.frames.last};
      return;
    case PromptCategory::simultaneous: return;
  }
}

void PromptMatcher::joint_run(const ValueRun& run) {
  if (run.value == 1 && run.frames.length() >= min_run_) found_ = run.frames;
}

void PromptMatcher::add(const KpSequence& piece, int64_t first_frame) {
  const Clause& a = prompt_.first;
  const Clause& b = prompt_.second;
  for (int64_t i = 0; i < piece.frames && !found_; ++i) {
    const int64_t f = first_frame + i;
    if (prompt_.category == PromptCategory::simultaneous) {
      const bool both = piece.at(i, a.column) == a.sign && piece.at(i, b.column) == b.sign;
      if (const auto run = both_.feed(f, both ? 1 : 0)) joint_run(*run);
      continue;
    }
    if (const auto run = first_.feed(f, piece.at(i, a.column))) clause_run(0, *run);
    if (prompt_.is_pair())
      if (const auto run = second_.feed(f, piece.at(i, b.column)); run && !found_) clause_run(1, *run);
  }
}

std::optional<FrameRange> PromptMatcher::finish(int64_t frames) {
  if (found_) return found_;
  if (prompt_.category == PromptCategory::simultaneous) {
    if (const auto run = both_.finish(frames)) joint_run(*run);
    return found_;
  }
  if (const auto run = first_.finish(frames)) clause_run(0, *run);
  if (prompt_.is_pair())
    if (const auto run = second_.finish(frames); run && !found_) clause_run(1, *run);
  return found_;
}

std::optional<FrameRange> evaluate_prompt(const Prompt& prompt, const KpSequence& seq, int min_run) {
  PromptMatcher matcher(prompt, min_run);
  matcher.add(seq, 0);
  return matcher.finish(seq.frames);
}

}  // namespace kpe
