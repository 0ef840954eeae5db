#include "engine/describe/motion_description.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kpe {
namespace {

// A run followed without a gap by a run of the opposite sign of the same
// phrase reads as one sign change; each run takes part in at most one.
bool dynamic(PhraseType t) { return t != PhraseType::prpp && t != PhraseType::lop; }

std::vector<DescribedPhrase> phrases_of(const std::vector<PhraseRun>& runs, const Catalog& catalog) {
  std::vector<DescribedPhrase> out;
  std::vector<bool> used(runs.size(), false);
  for (size_t i = 0; i < runs.size(); ++i) {
    if (used[i]) continue;
    const PhraseRun& r = runs[i];
    size_t next = runs.size();
    for (size_t j = i + 1; j < runs.size() && runs[j].frames.first <= r.frames.last + 1; ++j)
      if (!used[j] && runs[j].column == r.column && runs[j].frames.first == r.frames.last + 1) next = j;
    if (next < runs.size()) {
      used[next] = true;
      const PhraseRun& s = runs[next];
      const double len = static_cast<double>(r.frames.length() + s.frames.length());
      out.push_back({catalog[r.column].flip_text(r.sign, FlipWording::fixed), {r.frames.first, s.frames.last},
                     (r.magnitude * r.frames.length() + s.magnitude * s.frames.length()) / len, true});
    } else {
      out.push_back({catalog[r.column].text(r.sign), r.frames, r.magnitude, dynamic(catalog[r.column].type)});
    }
  }
  return out;
}

std::string seconds(int64_t frame, double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", static_cast<double>(frame) / fps);
  return buf;
}

}  // namespace

PhraseRunCollector::PhraseRunCollector(const Catalog& catalog, std::span<const uint8_t> available, int min_run,
                                       int64_t max_runs)
    : catalog_(&catalog), min_run_(min_run), max_runs_(max_runs) {
  for (int c = 0; c < catalog.size(); ++c)
    if (available.empty() || available[c]) columns_.push_back({c, {}});
}

// A run's magnitude is the mean |indicator| over it, summed in frame order
// from the run's first frame, whichever pieces it spans.
void PhraseRunCollector::ended(const Column& c, const std::optional<ValueRun>& run) {
  if (!run || run->value == 0 || run->frames.length() < min_run_) return;
  const double magnitude = with_indicators_ ? c.magnitude_sum / static_cast<double>(run->frames.length()) : 0.0;
  runs_.push_back({c.column, run->value, run->frames, magnitude});
}

void PhraseRunCollector::end_open_runs(int64_t frames) {
  for (const Column& c : columns_) ended(c, c.runs.finish(frames));
}

void PhraseRunCollector::add(const KpSequence& piece, const float* indicators, int64_t first_frame) {
  with_indicators_ = indicators != nullptr;
  if (stopped_at_) return;
  for (int64_t i = 0; i < piece.frames; ++i) {
    for (Column& c : columns_) {
      if (const auto run = c.runs.feed(first_frame + i, piece.at(i, c.column))) {
        ended(c, run);
        c.magnitude_sum = 0.0;
      }
      if (indicators) c.magnitude_sum += std::fabs(indicators[i * kNumPhrases + c.column]);
    }
    if (static_cast<int64_t>(runs_.size()) >= max_runs_) {
      stopped_at_ = first_frame + i + 1;
      end_open_runs(*stopped_at_);
      return;
    }
  }
}

MotionDescription PhraseRunCollector::finish(int64_t frames, double fps) {
  if (!stopped_at_) end_open_runs(frames);
  const Catalog& catalog = *catalog_;
  MotionDescription d;
  d.frames = frames;
  d.fps = fps;
  d.described_frames = stopped_at_.value_or(frames);
  d.max_runs = max_runs_;
  d.runs = std::move(runs_);
  // Runs of one column never start together, so this order is total.
  std::sort(d.runs.begin(), d.runs.end(), [](const PhraseRun& a, const PhraseRun& b) {
    return a.frames.first != b.frames.first ? a.frames.first < b.frames.first : a.column < b.column;
  });
  std::vector<DescribedPhrase> phrases = phrases_of(d.runs, catalog);  // in start order
  const int64_t span_frames = std::max<int64_t>(1, std::llround(fps));
  for (DescribedPhrase& p : phrases) {
    if (d.spans.empty() || p.frames.first >= d.spans.back().frames.first + span_frames)
      d.spans.push_back({p.frames, {}});
    DescriptionSpan& span = d.spans.back();
    span.frames.last = std::max(span.frames.last, p.frames.last);
    span.phrases.push_back(std::move(p));  // moved, not copied: one text per phrase is held
  }
  for (DescriptionSpan& span : d.spans)
    std::stable_sort(span.phrases.begin(), span.phrases.end(), [](const DescribedPhrase& a, const DescribedPhrase& b) {
      if (a.motion != b.motion) return a.motion;
      return a.frames.length() != b.frames.length() ? a.frames.length() > b.frames.length() : a.magnitude > b.magnitude;
    });
  return d;
}

MotionDescription describe_motion(const KpSequence& seq, const Catalog& catalog, std::span<const uint8_t> available,
                                  const float* indicators, int min_run, double fps) {
  PhraseRunCollector collector(catalog, available, min_run);
  collector.add(seq, indicators, 0);
  return collector.finish(seq.frames, fps);
}

std::string description_text(const MotionDescription& d, int max_phrases) {
  std::string out;
  for (const DescriptionSpan& span : d.spans) {
    out += seconds(span.frames.first, d.fps) + "-" + seconds(span.frames.last + 1, d.fps) + " s (frames " +
           std::to_string(span.frames.first) + "-" + std::to_string(span.frames.last) + "): ";
    const size_t shown = max_phrases > 0 ? std::min<size_t>(max_phrases, span.phrases.size()) : span.phrases.size();
    for (size_t i = 0; i < shown; ++i) out += (i ? "; " : "") + span.phrases[i].text;
    if (shown < span.phrases.size()) out += " (and " + std::to_string(span.phrases.size() - shown) + " more)";
    out += "\n";
  }
  if (d.cut())
    out += "(described up to frame " + std::to_string(d.described_frames) + " of " + std::to_string(d.frames) +
           ": at most " + std::to_string(d.max_runs) + " runs are kept per sequence)\n";
  return out;
}

}  // namespace kpe
