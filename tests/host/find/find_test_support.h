// The independent side of the find tests: KP with random-ish classes and
// indicators, and a brute force that judges every frame's run by walking
// out from it (tests/support/query_scan.h) under hand-written criteria.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/kpg/amplitude_criterion.h"
#include "host/find/find_run.h"
#include "host/hdf5/kp_file.h"
#include "tests/support/query_scan.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe::find_test {

inline const Catalog& paper() { return Catalog::get(Profile::paper); }
inline constexpr double kThreshold = 1e-4;

// The frames of an input: per sequence, classes and indicators
// [frames, 392], and the standing height the finder must use.
struct Frames {
  std::vector<std::string> names;
  std::vector<std::vector<int8_t>> kp;
  std::vector<std::vector<float>> indicators;
  std::vector<double> heights;
};

// Indicators that hold a sign for a while, sized around the default
// minimums (some runs pass, some do not), the classes taken from them at
// the threshold as extraction does.
inline Frames random_frames(const std::vector<int64_t>& lengths, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Frames out;
  for (size_t n = 0; n < lengths.size(); ++n) {
    const int64_t T = lengths[n];
    std::vector<float> ind(T * kNumPhrases);
    std::vector<int8_t> kp(T * kNumPhrases);
    for (int c = 0; c < kNumPhrases; ++c) {
      const bool diff = is_differenced(paper()[c].type);
      int sign = 0;
      double level = 0.0;
      for (int64_t f = 0; f < T; ++f) {
        if (u(rng) < 0.12) sign = static_cast<int>(rng() % 3) - 1;
        if (u(rng) < 0.3) level = u(rng);
        // differenced: up to 3 cm (or 0.12 rad) a frame; relations: up to 8 cm.
        const double size = diff ? (paper()[c].type == PhraseType::lap ? 0.12 : 0.03) * level : 0.08 * level;
        const float v = sign == 0 ? static_cast<float>((u(rng) - 0.5) * 1e-4) : static_cast<float>(sign * size);
        ind[f * kNumPhrases + c] = v;
        kp[f * kNumPhrases + c] = static_cast<int8_t>((v >= kThreshold) - (v <= -kThreshold));
      }
    }
    out.names.push_back("seq " + std::to_string(n));
    out.kp.push_back(std::move(kp));
    out.indicators.push_back(std::move(ind));
    out.heights.push_back(kReferenceHeight);
  }
  return out;
}

inline void write_kp_file(const std::string& path, const Frames& frames, bool with_indicators) {
  KpFileHeader header = kpe_test::kp_header(KpCompression::scaleoffset, with_indicators);
  header.available.assign(kNumPhrases, 1);
  KpWriter writer(path, header, true, kpe_test::test_pool());
  for (size_t n = 0; n < frames.names.size(); ++n) {
    const int64_t T = static_cast<int64_t>(frames.kp[n].size() / kNumPhrases);
    writer.append(frames.kp[n].data(), with_indicators ? frames.indicators[n].data() : nullptr, T,
                  std::vector<int64_t>{0, T}, std::vector<std::string>{frames.names[n]});
  }
  writer.commit();
}

// The brute force: the value a frame has for a clause under the criterion
// (its class, or a relation's indicator sign at the margin), the maximal
// run of it through the frame by walking out, its amplitude summed or
// minimised over those frames, judged by hand-written rules.
class BruteForce {
 public:
  BruteForce(const Frames& frames, size_t n, const CriterionSettings& s) : fr_(frames), n_(n), s_(s) {
    T_ = static_cast<int64_t>(frames.kp[n].size() / kNumPhrases);
    const double h = frames.heights[n];
    for (int t = 0; t < kNumPhraseTypes; ++t)
      minimum_[t] = s.min_amplitude[t].value_or(default_min_amplitude_per_height()[t] * (t == int(PhraseType::lap) ? 1.0 : h));
    // Adaptive's intensity: the largest |sum| over every class run of the type.
    for (int c = 0; c < kNumPhrases; ++c) {
      const PhraseType type = paper()[c].type;
      if (!is_differenced(type)) continue;
      for (int64_t f = 0; f < T_;) {
        int64_t e = f;
        double sum = 0;
        while (e < T_ && kp(e, c) == kp(f, c)) sum += ind(e++, c);
        if (kp(f, c) != 0) intensity_[int(type)] = std::max(intensity_[int(type)], std::fabs(sum));
        f = e;
      }
    }
  }
  int64_t frames() const { return T_; }

  std::optional<kpe_test::CountingRun> run_at(int64_t f, const Clause& k) const {
    const int c = k.column;
    const PhraseType type = paper()[c].type;
    const int t = static_cast<int>(type);
    const bool relation_margin = s_.criterion != Criterion::sign && !is_differenced(type);
    const double margin = std::max(kThreshold, minimum_[t]);
    const auto value = [&](int64_t g) {
      if (!relation_margin) return static_cast<int>(kp(g, c));
      return int(ind(g, c) >= margin) - int(ind(g, c) <= -margin);
    };
    if (value(f) != k.sign) return std::nullopt;
    int64_t a = f, b = f;
    while (a > 0 && value(a - 1) == k.sign) --a;
    while (b + 1 < T_ && value(b + 1) == k.sign) ++b;
    double sum = 0, least = 1e300;
    for (int64_t g = a; g <= b; ++g) {
      sum += ind(g, c);
      least = std::min(least, std::fabs(static_cast<double>(ind(g, c))));
    }
    const double amplitude = is_differenced(type) ? std::fabs(sum) : least;
    if (b - a + 1 < s_.min_run) return std::nullopt;
    if (s_.criterion == Criterion::amplitude && is_differenced(type) && amplitude < minimum_[t]) return std::nullopt;
    if (s_.criterion == Criterion::adaptive && is_differenced(type) &&
        amplitude < std::max(minimum_[t], 0.25 * intensity_[t]))
      return std::nullopt;
    return kpe_test::CountingRun{{a, b}, amplitude};
  }

 private:
  int8_t kp(int64_t f, int c) const { return fr_.kp[n_][f * kNumPhrases + c]; }
  float ind(int64_t f, int c) const { return fr_.indicators[n_][f * kNumPhrases + c]; }
  const Frames& fr_;
  size_t n_;
  CriterionSettings s_;
  int64_t T_ = 0;
  PerType minimum_{}, intensity_{};
};

inline std::vector<FindMatch> brute_force(const Frames& frames, const PhraseQuery& q, const CriterionSettings& s,
                                   int64_t limit = INT64_MAX) {
  std::vector<FindMatch> out;
  for (size_t n = 0; n < frames.names.size(); ++n) {
    const BruteForce bf(frames, n, s);
    const kpe_test::QueryScan scan(bf.frames(), s.min_run,
                                   [&](int64_t f, const Clause& k) { return bf.run_at(f, k); });
    for (const QueryMatch& m : scan.matches(q))
      if (static_cast<int64_t>(out.size()) < limit)
        out.push_back({frames.names[n], m.frames, m.frames.first / 30.0, (m.frames.last + 1) / 30.0, m.amplitude});
  }
  return out;
}

inline void expect_same(const std::vector<FindMatch>& found, const std::vector<FindMatch>& expected, const std::string& what) {
  const auto listed = [](const std::vector<FindMatch>& ms) {
    std::string out;
    for (const FindMatch& m : ms)
      out += " " + m.name + ":" + std::to_string(m.frames.first) + "-" + std::to_string(m.frames.last);
    return out;
  };
  ASSERT_EQ(found.size(), expected.size()) << what << "\nfound:" << listed(found) << "\nexpected:" << listed(expected);
  for (size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i].name, expected[i].name) << what << " match " << i;
    EXPECT_EQ(found[i].frames, expected[i].frames) << what << " match " << i;
    EXPECT_DOUBLE_EQ(found[i].start_seconds, expected[i].start_seconds);
    EXPECT_DOUBLE_EQ(found[i].end_seconds, expected[i].end_seconds);
    // The index stores amplitudes as float.
    EXPECT_NEAR(found[i].amplitude, expected[i].amplitude, 1e-6 * (1 + expected[i].amplitude)) << what;
  }
}

}  // namespace kpe::find_test
