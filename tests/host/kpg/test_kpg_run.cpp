// kpe kpg eval over corpora of constructed motions whose answers are known by
// hand: a standing pose whose left wrist rises for 10 frames and falls for
// 10, scored against prompts that hold or miss on it; replications; phrases
// a skeleton lacks; the prompt-file form; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/base/error.h"
#include "engine/motion/skeleton.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/kpg/kpg_eval_run.h"
#include "tests/support/standing_pose.h"
#include "tests/support/test_hdf5_support.h"
#include "tests/support/vulkan_test_support.h"  // a validation message fails the Vulkan case

namespace kpe {
namespace {

using kpe_test::standing_pose;
using kpe_test::TempDir;
constexpr int kFrames = 20;

// The left wrist rises 1 cm a frame over frames 1..9 and falls 1 cm a frame
// over 10..19 (`moving`), or stays still. Joints are written at the
// skeleton's source indices.
void append_motion(CorpusData& data, const Skeleton& skeleton, bool moving) {
  auto pose = standing_pose();
  for (int f = 0; f < kFrames; ++f) {
    if (moving) pose[index(Joint::left_wrist)][2] = 1.0f + 0.01f * static_cast<float>(f < 10 ? f : 18 - f);
    std::vector<float> frame(static_cast<size_t>(data.num_joints) * 3, 0.0f);
    for (int j = 0; j < kNumJoints; ++j)
      if (skeleton.kp_index[j] >= 0)
        for (int k = 0; k < 3; ++k) frame[skeleton.kp_index[j] * 3 + k] = pose[j][k];
    data.joints.insert(data.joints.end(), frame.begin(), frame.end());
  }
  data.offsets.push_back(data.offsets.back() + kFrames);
}

struct Expected {
  const char* prompt;
  std::optional<FrameRange> moving;  // where it holds on the moving motion
  std::optional<FrameRange> still;   // on the still one
};

const std::vector<Expected>& expectations() {
  static const std::vector<Expected> e = {
      {"left wrist moves upwards", FrameRange{0, 9}, {}},
      {"left wrist moves downwards", FrameRange{10, 19}, {}},
      {"left wrist moves upwards then downwards", FrameRange{5, 14}, {}},
      {"left wrist moves downwards then upwards", {}, {}},
      {"left wrist moves upwards twice", {}, {}},
      {"left wrist moves upwards then left wrist moves towards left knee", FrameRange{0, 19}, {}},
      {"left wrist moves towards left knee then left wrist moves upwards", {}, {}},
      {"left wrist moves upwards. Simultaneously, left wrist moves away from left knee", FrameRange{0, 9}, {}},
      {"left wrist moves upwards. Simultaneously, left wrist moves towards left knee", {}, {}},
      {"the person moves forwards", {}, {}},
      {"left wrist is above left knee", FrameRange{0, 19}, FrameRange{0, 19}},
      {"left elbow is at the left of left eye", FrameRange{0, 19}, FrameRange{0, 19}},
  };
  return e;
}

// rep0: the moving motion for every prompt; rep1: the still one.
CorpusData constructed_corpus(const std::string& skeleton_name, int joints) {
  const Skeleton& skeleton = skeleton_by_name(skeleton_name);
  CorpusData data;
  data.skeleton = skeleton_name;
  data.num_joints = joints;
  for (int rep = 0; rep < 2; ++rep)
    for (size_t i = 0; i < expectations().size(); ++i) {
      append_motion(data, skeleton, rep == 0);
      data.names.push_back("rep" + std::to_string(rep) + "/" + std::to_string(i));
      data.texts.push_back(expectations()[i].prompt);
    }
  return data;
}

// kpg eval of the corpus dir/gen.h5 as it is.
KpgEvalResult eval_written(const TempDir& dir, const std::string& device = "cpu", const std::string& prompts = "") {
  KpgEvalRequest r;
  r.motions = dir.file("gen.h5");
  r.prompts = prompts;
  r.device = device;
  r.threads = 2;
  return run_kpg_eval(r);
}

KpgEvalResult eval(const TempDir& dir, const CorpusData& data, const std::string& device = "cpu",
                   const std::string& prompts = "") {
  write_corpus(dir.file("gen.h5"), data, true);
  return eval_written(dir, device, prompts);
}

void expect_known_answers(const KpgEvalResult& result, bool eyes) {
  const size_t n = expectations().size();
  ASSERT_EQ(result.samples.size(), 2 * n);
  for (size_t k = 0; k < 2 * n; ++k) {
    const Expected& e = expectations()[k % n];
    const KpgSample& s = result.samples[k];
    SCOPED_TRACE(s.name + ": " + e.prompt);
    EXPECT_EQ(s.prompt, e.prompt);
    if (!eyes && std::string(e.prompt).find("eye") != std::string::npos) {
      EXPECT_FALSE(s.hit.has_value());
      EXPECT_FALSE(s.frames.has_value());
      continue;
    }
    const std::optional<FrameRange>& frames = k < n ? e.moving : e.still;
    ASSERT_TRUE(s.hit.has_value());
    EXPECT_EQ(*s.hit, frames.has_value());
    EXPECT_EQ(s.frames, frames);
  }
}

TEST(KpgRun, ConstructedMotionsKp17) {
  TempDir dir;
  const KpgEvalResult r = eval(dir, constructed_corpus("kp17", kNumJoints));
  expect_known_answers(r, true);
  const KpgScore& s = r.score;
  EXPECT_EQ(s.evaluated, 24);
  EXPECT_EQ(s.not_evaluated, 0);
  EXPECT_DOUBLE_EQ(s.accuracy, 9.0 / 24.0);  // 7 on the moving motion, 2 on the still one
  ASSERT_TRUE(s.replications);
  EXPECT_EQ(s.replications->count, 2);
  EXPECT_DOUBLE_EQ(s.replications->mean, (7.0 / 12 + 2.0 / 12) / 2);
  EXPECT_NEAR(s.replications->conf_interval, 1.96 * (5.0 / 24) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(s.per_category.at("flip").count, 4);
  EXPECT_DOUBLE_EQ(s.per_category.at("flip").accuracy, 0.25);
  EXPECT_EQ(s.per_type.at("gvp").count, 2);
  EXPECT_DOUBLE_EQ(s.per_type.at("gvp").accuracy, 0.0);
  // The still motion has no dynamic run at all; the moving one has some.
  for (size_t k = 0; k < r.samples.size(); ++k) {
    if (k < 12) EXPECT_GT(r.samples[k].activity, 0.0);
    else EXPECT_EQ(r.samples[k].activity, 0.0);
  }
  EXPECT_EQ(r.frames, 24 * kFrames);
}

// The moving motion's wrist rises 1 cm a frame over frames 0..9 (frame 0
// takes frame 1's change: 10 cm summed) and falls 1 cm a frame over
// 10..19; on the still motion it stays 0.5 m above the knee.
TEST(KpgRun, AmplitudesOfConstructedMotions) {
  TempDir dir;
  write_corpus(dir.file("gen.h5"), constructed_corpus("kp17", kNumJoints), true);
  KpgEvalRequest r;
  r.motions = dir.file("gen.h5");
  r.device = "cpu";
  r.threads = 2;
  const size_t n = expectations().size();
  const KpgEvalResult sign = run_kpg_eval(r);
  for (size_t k : {0, 1, 2}) {  // up, down, up then down
    SCOPED_TRACE(sign.samples[k].prompt);
    ASSERT_TRUE(sign.samples[k].amplitude);
    EXPECT_NEAR(*sign.samples[k].amplitude, 0.10, 1e-5);
    EXPECT_EQ(sign.samples[k].hit_amplitude, false);  // under the default 0.08 x 1.66 m = 13 cm
  }
  ASSERT_TRUE(sign.samples[n + 10].amplitude);  // "left wrist is above left knee", still
  EXPECT_NEAR(*sign.samples[n + 10].amplitude, 0.5, 1e-5);
  EXPECT_FALSE(sign.samples[n].amplitude);  // a miss has none
  EXPECT_EQ(sign.samples[n].hit_amplitude, false);

  // Minimums on either side of the 10 cm.
  r.criterion = Criterion::amplitude;
  r.min_amplitude[static_cast<int>(PhraseType::pp)] = 0.12;
  const KpgEvalResult high = run_kpg_eval(r);
  EXPECT_EQ(high.samples[0].hit, false);
  EXPECT_EQ(high.samples[0].hit_sign, true);
  EXPECT_FALSE(high.samples[0].frames);
  EXPECT_DOUBLE_EQ(high.sign_score.accuracy, sign.score.accuracy);  // accuracy stays the sign rule's
  r.min_amplitude[static_cast<int>(PhraseType::pp)] = 0.09;
  const KpgEvalResult low = run_kpg_eval(r);
  EXPECT_EQ(low.samples[0].hit, true);
  EXPECT_EQ(low.samples[0].frames, (FrameRange{0, 9}));
  // A margin above the wrist's 0.5 m over the knee: the relation no longer holds.
  r.min_amplitude[static_cast<int>(PhraseType::prpp)] = 0.6;
  EXPECT_EQ(run_kpg_eval(r).samples[n + 10].hit, false);
}

TEST(KpgRun, PhrasesTheSkeletonLacksAreNotEvaluated) {
  TempDir dir;
  const KpgEvalResult r = eval(dir, constructed_corpus("smpl", 24));  // no eyes
  expect_known_answers(r, false);
  EXPECT_EQ(r.score.evaluated, 22);
  EXPECT_EQ(r.score.not_evaluated, 2);
  EXPECT_DOUBLE_EQ(r.score.accuracy, 7.0 / 22.0);  // 6 moving, 1 still
}

TEST(KpgRun, PromptFileWithLineNumbers) {
  TempDir dir;
  CorpusData data = constructed_corpus("kp17", kNumJoints);
  const size_t n = expectations().size();
  {
    std::ofstream out(dir.file("prompts.txt"));  // in reverse order
    for (size_t i = n; i-- > 0;) out << expectations()[i].prompt << "\n";
  }
  // Names point at the lines; the texts are ignored.
  for (size_t k = 0; k < data.names.size(); ++k) {
    const size_t slash = data.names[k].find('/');
    data.names[k] = data.names[k].substr(0, slash + 1) + std::to_string(n - 1 - k % n);
    data.texts[k] = "not a prompt";
  }
  expect_known_answers(eval(dir, data, "cpu", dir.file("prompts.txt")), true);

  // Every replication must hold every line once.
  {
    std::ofstream out(dir.file("more.txt"));
    for (size_t i = n; i-- > 0;) out << expectations()[i].prompt << "\n";
    out << "left wrist moves leftwards\n";
  }
  try {
    eval(dir, data, "cpu", dir.file("more.txt"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("gen.h5") + ": replication 0 has 0 motions for line 12 of " +
                                         dir.file("more.txt") + " (one per line expected)");
  }
  // Line 11 twice, line 10 never: a corpus kpe writes holds each name once
  // (write_corpus refuses this one), so the names are rewritten as another
  // tool (h5py) could write them.
  write_corpus(dir.file("gen.h5"), data, true);
  std::vector<std::string> names = data.names;
  names[1] = "rep0/" + std::to_string(n - 1);
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(dir.file("gen.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_TRUE(file.valid());
    ASSERT_GE(H5Ldelete(file.get(), "names", H5P_DEFAULT), 0);
    write_string_dataset(file.get(), "names", names, dir.file("gen.h5"));
  }
  try {
    eval_written(dir, "cpu", dir.file("prompts.txt"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("gen.h5") + ": replication 0 has 0 motions for line 10 of " +
                                         dir.file("prompts.txt") + " (one per line expected)");
  }
}

TEST(KpgRun, VulkanScoresAsCpu) {
  TempDir dir;
  const KpgEvalResult cpu = eval(dir, constructed_corpus("kp17", kNumJoints));
  KpgEvalResult vulkan;
  try {
    vulkan = eval(dir, constructed_corpus("kp17", kNumJoints), "vulkan");
  } catch (const DeviceError& e) {
    if (std::getenv("CI")) throw;
    GTEST_SKIP() << e.what();
  }
  expect_known_answers(vulkan, true);
  EXPECT_DOUBLE_EQ(vulkan.score.accuracy, cpu.score.accuracy);
  // The amplitudes from the device's float indicators.
  EXPECT_DOUBLE_EQ(vulkan.amplitude_score.accuracy, cpu.amplitude_score.accuracy);
  for (size_t k = 0; k < cpu.samples.size(); ++k) {
    EXPECT_EQ(vulkan.samples[k].hit_amplitude, cpu.samples[k].hit_amplitude) << k;
    ASSERT_EQ(vulkan.samples[k].amplitude.has_value(), cpu.samples[k].amplitude.has_value()) << k;
    if (cpu.samples[k].amplitude) EXPECT_NEAR(*vulkan.samples[k].amplitude, *cpu.samples[k].amplitude, 1e-5) << k;
  }
}

void expect_input_error(const TempDir& dir, const CorpusData& data, const std::string& message,
                        const std::string& prompts = "") {
  try {
    eval(dir, data, "cpu", prompts);
    ADD_FAILURE() << "no error, expected " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(KpgRun, BadInput) {
  TempDir dir;
  const std::string gen = dir.file("gen.h5");
  CorpusData data = constructed_corpus("kp17", kNumJoints);
  CorpusData no_texts = data;
  no_texts.texts.clear();
  expect_input_error(dir, no_texts, gen + ": no /texts to take prompts from (give --prompts with line numbers in /names)");
  CorpusData bad_text = data;
  bad_text.texts[3] = "a person waves";
  expect_input_error(dir, bad_text, gen + ": sequence 'rep0/3': not a KPG prompt: 'a person waves'");
  CorpusData mixed = data;
  mixed.names[5] = "sample5";
  expect_input_error(dir, mixed, gen + ": sequence 'sample5': not named rep{r}/... like the sequences before it");
  {
    std::ofstream out(dir.file("short.txt"));
    out << "left wrist moves upwards\n";
  }
  expect_input_error(dir, data,
                     gen + ": sequence 'rep0/1': not a line number of " + dir.file("short.txt") + " (0..0)",
                     dir.file("short.txt"));
}

}  // namespace
}  // namespace kpe
