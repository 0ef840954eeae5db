// Motion descriptions and the SVG timeline on hand-built KP sequences: runs,
// sign changes merged, time spans, salience order, the text form; the SVG
// parsed back as XML (by Python's standard library, skipped without
// python3) with the expected rows and cells.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "engine/describe/kp_timeline_svg.h"
#include "engine/describe/motion_description.h"

namespace kpe {
namespace {

// Columns: 2 pp left wrist ud, 5 pp right wrist ud, 115 prpp left wrist /
// right wrist rl, 381 lap left arm.
constexpr int kUp = 2, kRightUp = 5, kRel = 115, kArm = 381;

struct Kp {
  std::vector<int8_t> cells;
  int64_t frames;
  explicit Kp(int64_t f) : cells(f * kNumPhrases, 0), frames(f) {}
  void set(int column, const std::string& pattern, int64_t from = 0) {
    for (size_t i = 0; i < pattern.size(); ++i)
      cells[(from + i) * kNumPhrases + column] = pattern[i] == '+' ? 1 : pattern[i] == '-' ? -1 : 0;
  }
  KpSequence seq() const { return {cells.data(), frames}; }
};

const Catalog& paper() { return Catalog::get(Profile::paper); }

TEST(Describe, RunsSpansAndSalience) {
  Kp kp(50);
  kp.set(kUp, "+++++-----");                // a sign change, frames 0-9
  kp.set(kRel, std::string(50, '-'));       // a relation all along
  kp.set(kRightUp, "0++++++0");             // frames 1-6, a shorter motion
  kp.set(kArm, "++++");                     // m-1: no run
  kp.set(kArm, "------", 40);               // frames 40-45: a second span
  const MotionDescription d = describe_motion(kp.seq(), paper(), {}, nullptr, 5);
  ASSERT_EQ(d.runs.size(), 5u);  // by start, then column
  EXPECT_EQ(d.runs[0].column, kUp);
  EXPECT_EQ(d.runs[0].frames, (FrameRange{0, 4}));
  EXPECT_EQ(d.runs[1].column, kRel);
  EXPECT_EQ(d.runs[1].sign, -1);
  EXPECT_EQ(d.runs[2].column, kRightUp);
  EXPECT_EQ(d.runs[3].frames, (FrameRange{5, 9}));
  EXPECT_EQ(d.runs[4].column, kArm);
  ASSERT_EQ(d.spans.size(), 2u);
  EXPECT_EQ(d.spans[0].frames, (FrameRange{0, 49}));
  ASSERT_EQ(d.spans[0].phrases.size(), 3u);
  // Motion first, the longer first; the relation that holds all along last.
  EXPECT_EQ(d.spans[0].phrases[0].text, "left wrist moves upwards then downwards");
  EXPECT_EQ(d.spans[0].phrases[0].frames, (FrameRange{0, 9}));
  EXPECT_EQ(d.spans[0].phrases[1].text, "right wrist moves upwards");
  EXPECT_EQ(d.spans[0].phrases[2].text, "left wrist is at the left of right wrist");
  EXPECT_EQ(d.spans[1].frames, (FrameRange{40, 45}));
  EXPECT_EQ(description_text(d),
            "0.00-1.67 s (frames 0-49): left wrist moves upwards then downwards; right wrist moves upwards; "
            "left wrist is at the left of right wrist\n"
            "1.33-1.53 s (frames 40-45): left arm bends\n");
  EXPECT_EQ(description_text(d, 1),
            "0.00-1.67 s (frames 0-49): left wrist moves upwards then downwards (and 2 more)\n"
            "1.33-1.53 s (frames 40-45): left arm bends\n");
}

TEST(Describe, MagnitudeBreaksTiesAndUnavailableColumnsAreLeftOut) {
  Kp kp(10);
  kp.set(kUp, "+++++");
  kp.set(kRightUp, "+++++");
  std::vector<float> indicators(kp.cells.size(), 0.0f);
  for (int f = 0; f < 5; ++f) {
    indicators[f * kNumPhrases + kUp] = 0.01f;
    indicators[f * kNumPhrases + kRightUp] = -0.03f;
  }
  const MotionDescription d = describe_motion(kp.seq(), paper(), {}, indicators.data(), 5);
  ASSERT_EQ(d.spans.size(), 1u);
  ASSERT_EQ(d.spans[0].phrases.size(), 2u);
  EXPECT_EQ(d.spans[0].phrases[0].text, "right wrist moves upwards");
  EXPECT_NEAR(d.spans[0].phrases[0].magnitude, 0.03, 1e-7);
  std::vector<uint8_t> available(kNumPhrases, 1);
  available[kRightUp] = 0;
  const MotionDescription without = describe_motion(kp.seq(), paper(), available, indicators.data(), 5);
  ASSERT_EQ(without.runs.size(), 1u);
  EXPECT_EQ(without.runs[0].column, kUp);
}

TEST(Describe, SvgIsWellFormedWithTheExpectedRows) {
  if (std::system("python3 -c 'import xml.etree.ElementTree' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  Kp kp(300);  // a 10-second clip
  kp.set(kUp, std::string(20, '+') + std::string(30, '-') + "+++");
  kp.set(kRel, std::string(300, '-'));
  kp.set(kArm, "++++0000++++");  // no run of 5: no row
  kp.set(390, std::string(100, '+'), 150);
  const std::string svg = kp_timeline_svg(kp_timeline(kp.seq()), paper(), {}, {"clip <1> & \"more\"", 30.0, 5});
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "kpe_test_timeline.svg").string(), out = (dir / "kpe_test_timeline.txt").string();
  std::ofstream(path) << svg;
  const std::string script =
      "import sys, xml.etree.ElementTree as E\n"
      "ns = {'s': 'http://www.w3.org/2000/svg'}\n"
      "root = E.parse(sys.argv[1]).getroot()\n"
      "types = [g.get('data-type') for g in root.iter('{http://www.w3.org/2000/svg}g') if g.get('class') == 'type']\n"
      "rows = [g.get('data-phrase') for g in root.iter('{http://www.w3.org/2000/svg}g') if g.get('class') == 'phrase']\n"
      "pos = len([r for r in root.iter('{http://www.w3.org/2000/svg}rect') if r.get('class') == 'pos'])\n"
      "neg = len([r for r in root.iter('{http://www.w3.org/2000/svg}rect') if r.get('class') == 'neg'])\n"
      "ticks = [t.text for t in root.find(\"s:g[@class='axis']\", ns).iter('{http://www.w3.org/2000/svg}text')]\n"
      "print(' '.join(types)); print(' '.join(rows)); print(pos, neg); print(' '.join(ticks).replace(' s', 's'))\n"
      "print(root.find('s:text', ns).text)\n";
  const std::string script_path = (dir / "kpe_test_timeline.py").string();
  std::ofstream(script_path) << script;
  ASSERT_EQ(std::system(("python3 " + script_path + " " + path + " > " + out).c_str()), 0);
  std::ifstream in(out);
  std::string types, rows, cells, ticks, title;
  std::getline(in, types);
  std::getline(in, rows);
  std::getline(in, cells);
  std::getline(in, ticks);
  std::getline(in, title);
  EXPECT_EQ(types, "pp prpp gvp");
  EXPECT_EQ(rows, "pp:left_wrist:ud prpp:left_wrist:right_wrist:rl gvp:fb");
  EXPECT_EQ(cells, "3 2");  // kUp: +, -, +; kRel: -; gvp: +
  EXPECT_EQ(ticks, "0s 1s 2s 3s 4s 5s 6s 7s 8s 9s 10s");
  EXPECT_EQ(title, "clip <1> & \"more\"");
  for (const std::string& p : {path, out, script_path}) std::filesystem::remove(p);
}

// Fed in random pieces, the collector and the timeline builder give the
// runs (magnitudes to the bit), text and picture of the whole sequence.
TEST(Describe, PiecesGiveTheDescriptionAndTimelineOfTheWhole) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    Kp kp(300);
    for (int column : {kUp, kRightUp, kRel, kArm}) {
      std::string pattern;
      while (pattern.size() < 300) pattern += std::string(1 + rng() % 15, "+-0"[rng() % 3]);
      kp.set(column, pattern.substr(0, 300));
    }
    std::vector<float> indicators(kp.cells.size());
    for (float& v : indicators) v = std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
    PhraseRunCollector collector(paper(), {}, 5);
    KpTimelineBuilder timeline;
    for (int64_t f = 0; f < kp.frames;) {
      const int64_t n = std::min<int64_t>(kp.frames - f, 1 + rng() % 20);
      const KpSequence piece{kp.cells.data() + f * kNumPhrases, n};
      collector.add(piece, indicators.data() + f * kNumPhrases, f);
      timeline.add(piece, f);
      f += n;
    }
    const MotionDescription split = collector.finish(kp.frames, 30.0);
    const MotionDescription whole = describe_motion(kp.seq(), paper(), {}, indicators.data(), 5);
    ASSERT_EQ(split.runs.size(), whole.runs.size());
    EXPECT_GT(whole.runs.size(), 10u);
    for (size_t i = 0; i < whole.runs.size(); ++i) {
      EXPECT_EQ(split.runs[i].column, whole.runs[i].column);
      EXPECT_EQ(split.runs[i].sign, whole.runs[i].sign);
      EXPECT_EQ(split.runs[i].frames, whole.runs[i].frames);
      EXPECT_EQ(split.runs[i].magnitude, whole.runs[i].magnitude);
    }
    EXPECT_EQ(description_text(split), description_text(whole));
    EXPECT_EQ(kp_timeline_svg(timeline.finish(kp.frames), paper(), {}, {"t", 30.0, 5}),
              kp_timeline_svg(kp_timeline(kp.seq()), paper(), {}, {"t", 30.0, 5}));
  }
}

}  // namespace
}  // namespace kpe
