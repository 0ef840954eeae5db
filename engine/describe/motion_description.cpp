#include "engine/describe/motion_description.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kpe {
namespace {

double mean_magnitude(const float* indicators, int column, const FrameRange& r) {
  if (!indicators) return 0.0;
  double sum = 0.0;
  for (int64_t f = r.first; f <= r.last; ++f) sum += std::fabs(indicators[f * kNumPhrases + column]);
  return sum / static_cast<double>(r.length());
}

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

MotionDescription describe_motion(const KpSequence& seq, const Catalog& catalog, std::span<const uint8_t> available,
                                  const float* indicators, int min_run, double fps) {
  MotionDescription d;
  d.frames = seq.frames;
  d.fps = fps;
  for (int c = 0; c < catalog.size(); ++c) {
    if (!available.empty() && !available[c]) continue;
    for (int sign : {1, -1})
      for (const FrameRange& r : phrase_runs(seq, c, sign, min_run))
        d.runs.push_back({c, sign, r, mean_magnitude(indicators, c, r)});
  }
  std::sort(d.runs.begin(), d.runs.end(), [](const PhraseRun& a, const PhraseRun& b) {
    return a.frames.first != b.frames.first ? a.frames.first < b.frames.first : a.column < b.column;
  });
  const std::vector<DescribedPhrase> phrases = phrases_of(d.runs, catalog);  // in start order
  const int64_t span_frames = std::max<int64_t>(1, std::llround(fps));
  for (const DescribedPhrase& p : phrases) {
    if (d.spans.empty() || p.frames.first >= d.spans.back().frames.first + span_frames)
      d.spans.push_back({p.frames, {}});
    DescriptionSpan& span = d.spans.back();
    span.frames.last = std::max(span.frames.last, p.frames.last);
    span.phrases.push_back(p);
  }
  for (DescriptionSpan& span : d.spans)
    std::stable_sort(span.phrases.begin(), span.phrases.end(), [](const DescribedPhrase& a, const DescribedPhrase& b) {
      if (a.motion != b.motion) return a.motion;
      return a.frames.length() != b.frames.length() ? a.frames.length() > b.frames.length() : a.magnitude > b.magnitude;
    });
  return d;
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
  return out;
}

}  // namespace kpe
