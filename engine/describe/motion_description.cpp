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
  // The next run of the same column (runs are in start order and a column's
  // never overlap): the only one that can follow a run without a gap. A scan
  // of the runs starting before a run's end instead costs the square of
  // their number where relations hold all along.
  std::vector<size_t> successor(runs.size(), runs.size());
  std::vector<size_t> latest(kNumPhrases, runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    size_t& last = latest[static_cast<size_t>(runs[i].column)];
    if (last < runs.size()) successor[last] = i;
    last = i;
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    if (used[i]) continue;
    const PhraseRun& r = runs[i];
    size_t next = successor[i];
    if (next < runs.size() && (used[next] || runs[next].frames.first != r.frames.last + 1)) next = runs.size();
    if (next < runs.size()) {
      used[next] = true;
      const PhraseRun& s = runs[next];
      const double len = static_cast<double>(r.frames.length() + s.frames.length());
      out.push_back({catalog[r.column].flip_text(r.sign, FlipWording::fixed), {r.frames.first, s.frames.last},
                     (r.magnitude * r.frames.length() + s.magnitude * s.frames.length()) / len,
                     std::max(r.salience, s.salience), true});
    } else {
      out.push_back(
          {catalog[r.column].text(r.sign), r.frames, r.magnitude, r.salience, dynamic(catalog[r.column].type)});
    }
  }
  return out;
}

// A run's amplitude over its type's minimum: `minimum` (the criterion's, for
// this sequence), or under sign, and where a minimum was set to 0, the
// `reference`: the default minimum for this body.
double salience(const PhraseRun& r, const Catalog& catalog, const PerType& reference, const PerType& minimum,
                Criterion criterion) {
  const int t = static_cast<int>(catalog[r.column].type);
  const double m = criterion != Criterion::sign && minimum[t] > 0 ? minimum[t] : reference[t];
  return m > 0 ? r.amplitude / m : 0.0;
}

std::string seconds(int64_t frame, double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", static_cast<double>(frame) / fps);
  return buf;
}

}  // namespace

PhraseRunCollector::PhraseRunCollector(const Catalog& catalog, std::span<const uint8_t> available,
                                       const CriterionSettings& criterion, double height, double threshold,
                                       int64_t max_runs)
    : catalog_(&catalog),
      criterion_(criterion),
      height_(height),
      minimum_(min_amplitudes(criterion, height)),
      // The defaults alone: a --min-amplitude of 0 must not make its type's
      // runs unsalient.
      reference_minimum_(min_amplitudes({Criterion::amplitude, criterion.min_run, {}}, height)),
      max_runs_(max_runs) {
  for (int c = 0; c < catalog.size(); ++c)
    if (available.empty() || available[c]) {
      const PhraseType type = catalog[c].type;
      columns_.push_back({c, type, AmplitudeRunTracker(type, relation_margin(type, criterion, minimum_, threshold))});
    }
}

PhraseRunCollector::PhraseRunCollector(const Catalog& catalog, std::span<const uint8_t> available, int min_run,
                                       int64_t max_runs)
    : PhraseRunCollector(catalog, available, CriterionSettings{Criterion::sign, min_run, {}}, kReferenceHeight, 0.0,
                         max_runs) {}

// A run's magnitude is the mean |indicator| over it, summed in frame order
// from the run's first frame, whichever pieces it spans. Adaptive keeps the
// runs above its floor (run_counts with no intensity) until finish() knows
// the intensity.
void PhraseRunCollector::ended(const Column& c, const std::optional<AmplitudeRun>& run) {
  if (!run) return;
  const int t = static_cast<int>(c.type);
  intensity_[t] = std::max(intensity_[t], run->amplitude);  // of runs of any length (motion_intensity.h)
  if (run->frames.length() < criterion_.min_run) return;
  if (!run_counts(*run, c.type, criterion_, minimum_, PerType{})) return;
  const double magnitude = with_indicators_ ? c.magnitude_sum / static_cast<double>(run->frames.length()) : 0.0;
  runs_.push_back({c.column, run->sign, run->frames, magnitude, with_indicators_ ? run->amplitude : 0.0});
}

void PhraseRunCollector::end_open_runs(int64_t frames) {
  for (const Column& c : columns_) ended(c, c.runs.finish(frames));
}

void PhraseRunCollector::add(const KpSequence& piece, const float* indicators, int64_t first_frame) {
  with_indicators_ = indicators != nullptr;
  if (stopped_at_) return;
  for (int64_t i = 0; i < piece.frames; ++i) {
    const int64_t frame = first_frame + i;
    for (Column& c : columns_) {
      const float indicator = indicators ? indicators[i * kNumPhrases + c.column] : 0.0f;
      const std::optional<AmplitudeRun> run = c.runs.feed(frame, piece.at(i, c.column), indicator);
      ended(c, run);
      // A run that starts here sums its |indicator| from here. The tracker
      // returns no runs of sign 0, so a start is read from the open run, and
      // only where one can be: after a run ended or while none was open.
      if (run || !c.open) {
        const std::optional<AmplitudeRun> open = c.runs.finish(frame + 1);
        c.open = open.has_value();
        if (!open || open->frames.first == frame) c.magnitude_sum = 0.0;
      }
      if (indicators) c.magnitude_sum += std::fabs(indicator);
    }
    if (static_cast<int64_t>(runs_.size()) >= max_runs_) {
      stopped_at_ = frame + 1;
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
  d.criterion = criterion_.criterion;
  d.with_amplitudes = with_indicators_;
  d.height = height_;
  d.min_amplitude = minimum_;
  // Adaptive: the dynamic types' minimums raised by the intensity, which
  // only the whole sequence knows.
  if (criterion_.criterion == Criterion::adaptive) {
    std::erase_if(runs_, [&](const PhraseRun& r) {
      return !run_counts({static_cast<int8_t>(r.sign), r.frames, r.amplitude}, catalog[r.column].type, criterion_,
                         minimum_, intensity_);
    });
    for (int t = 0; t < kNumPhraseTypes; ++t)
      if (is_differenced(static_cast<PhraseType>(t)))
        d.min_amplitude[t] = adaptive_minimum(minimum_[t], intensity_[t]);
  }
  for (PhraseRun& r : runs_) r.salience = salience(r, catalog, reference_minimum_, d.min_amplitude, criterion_.criterion);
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
  // Under sign the order is the paper's runs' as before amplitudes existed.
  const bool by_salience = criterion_.criterion != Criterion::sign;
  for (DescriptionSpan& span : d.spans)
    std::stable_sort(span.phrases.begin(), span.phrases.end(), [&](const DescribedPhrase& a, const DescribedPhrase& b) {
      if (a.motion != b.motion) return a.motion;
      if (by_salience && a.salience != b.salience) return a.salience > b.salience;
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

MotionDescription describe_motion(const KpSequence& seq, const Catalog& catalog, std::span<const uint8_t> available,
                                  const float* indicators, const CriterionSettings& criterion, double height,
                                  double threshold, double fps) {
  PhraseRunCollector collector(catalog, available, criterion, height, threshold);
  collector.add(seq, indicators, 0);
  return collector.finish(seq.frames, fps);
}

void to_source_rate(MotionDescription& d, double kp_fps, double source_fps, int64_t source_frames) {
  if (source_fps == kp_fps) return;
  const double scale = source_fps / kp_fps;
  const auto first = [&](int64_t f) {
    return std::clamp<int64_t>(static_cast<int64_t>(std::floor(static_cast<double>(f) * scale)), 0,
                               std::max<int64_t>(source_frames - 1, 0));
  };
  const auto range = [&](FrameRange r) {
    const int64_t a = first(r.first);
    const int64_t end = static_cast<int64_t>(std::ceil(static_cast<double>(r.last + 1) * scale));
    return FrameRange{a, std::clamp<int64_t>(end - 1, a, std::max<int64_t>(source_frames - 1, a))};
  };
  for (PhraseRun& r : d.runs) r.frames = range(r.frames);
  for (DescriptionSpan& s : d.spans) {
    s.frames = range(s.frames);
    for (DescribedPhrase& p : s.phrases) p.frames = range(p.frames);
  }
  d.described_frames = d.cut() ? first(d.described_frames) : source_frames;
  d.frames = source_frames;
  d.fps = source_fps;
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
