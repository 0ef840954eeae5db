// `kpe import` of the real recordings of ../shared/motion-samples (skipped
// without them): every BVH sample in one corpus at its own rate, the
// HumanML3D clips with their captions.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/npy.h"
#include "host/import/import_run.h"
#include "tests/host/import/import_run_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using namespace import_run_test;

TEST(ImportRecordings, AllBvhSamplesInOneCorpusAtTheirOwnRates) {
  const fs::path bvh = kpe_test::shared_dir() / "motion-samples" / "bvh";
  if (!fs::exists(bvh / "bandai-namco")) GTEST_SKIP() << "no " << bvh;
  TempDir dir;
  ImportRequest r = request_for({(bvh / "bandai-namco").string(), (bvh / "cmu").string()}, dir.file("c.h5"));
  r.check_plausibility = true;  // real bodies: every one passes
  const ImportSummary s = run_import(r);
  EXPECT_TRUE(s.failures.empty()) << s.failures.front().reason;
  EXPECT_EQ(s.sequences, 177);
  const Written w = read_written(dir.file("c.h5"));
  EXPECT_EQ(w.skeleton, "kp15");
  ASSERT_EQ(w.names.size(), 177u);
  EXPECT_EQ(w.names[0], "dataset-1_bow_active_001");
  EXPECT_EQ(w.names[174], "01_01");
  for (size_t n = 0; n < 174; ++n) EXPECT_EQ(w.fps[n], 30.0) << w.names[n];
  for (size_t n = 174; n < 177; ++n) EXPECT_EQ(w.fps[n], 120.0) << w.names[n];
  // One per distinct guess (centimetres, CMU units) and the up axis, once.
  ASSERT_EQ(w.notes.size(), 3u);
  kpe_test::expect_mentions(w.notes[0], {"as cm"});
  EXPECT_EQ(w.notes[1], kBvhUpNote);
  kpe_test::expect_mentions(w.notes[2], {"as cmu", "0.056444"});
  // People are 1.4-2 m tall: in the first frame of every clip, dashes and
  // crouches included, the head is 1-2.1 m above the lower foot (a wrong
  // unit is off by 5.6 times or more).
  for (size_t n = 0; n < 177; ++n) {
    const double head = w.at(n, 0, index(Joint::head))[2];
    const double foot = std::min(w.at(n, 0, index(Joint::left_foot))[2], w.at(n, 0, index(Joint::right_foot))[2]);
    EXPECT_GT(head - foot, 1.0) << w.names[n];
    EXPECT_LT(head - foot, 2.1) << w.names[n];
  }
}

TEST(ImportRecordings, HumanMl3dClipsWithTheirCaptions) {
  const fs::path clips = kpe_test::shared_dir() / "motion-samples" / "humanml3d";
  if (!fs::exists(clips)) GTEST_SKIP() << "no " << clips;
  TempDir dir;
  ImportRequest r = request_for({clips.string()}, dir.file("c.h5"));
  r.check_plausibility = true;
  EXPECT_TRUE(run_import(r).failures.empty());
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, (std::vector<std::string>{"000000", "012314"}));
  EXPECT_EQ(w.notes, std::vector<std::string>{kHumanml3dArraysNote});
  EXPECT_EQ(w.skeleton, "humanml3d");
  EXPECT_EQ(w.fps, (std::vector<double>{20.0, 20.0}));
  const std::vector<std::string> lines = kpe_test::read_lines(clips / "000000.txt");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(w.texts[0], lines[0].substr(0, lines[0].find('#')));
  EXPECT_EQ(w.texts[1], "");
  // The same frames as the .npy, y up turned to z up.
  for (size_t n = 0; n < 2; ++n) {
    const NpyArray<float> a = read_npy_file<float>((clips / (w.names[n] + ".npy")).string());
    ASSERT_EQ(a.shape[0], w.offsets[n + 1] - w.offsets[n]);
    for (int64_t t = 0; t < a.shape[0]; t += 13)
      for (int j = 0; j < 22; ++j) {
        const float* src = a.data.data() + (t * 22 + j) * 3;
        expect_point(w.at(n, t, j), z_up({src[0], src[1], src[2]}), 0);
      }
  }
}

}  // namespace
}  // namespace kpe
