// `kpe encode` on hostile inputs: each is refused with exit 1 and one clean
// line naming the file and the item, leaving nothing behind (an output that
// existed stays as it was).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <tuple>
#include <string>
#include <vector>

#include "host/hdf5/h5.h"
#include "host/encode/encoder_file.h"
#include "tests/engine/encode/tiny_encoders.h"
#include "tests/host/encode/features_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"
#include "tests/support/peak_memory_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;

const std::string kFixtures = KPE_ENCODE_FIXTURES;
// input_dim 5, as test::three_sequences.
const std::string kWeights = kFixtures + "/temos_d32_h1_l2_ff48_gelu_pre.h5";
const std::string kActor = kFixtures + "/actor_d64_h2_l2_ff128_gelu_classes7.h5";

// `kpe encode` fails with one clean line holding every one of `shown`, and
// the folder holds what it held before.
void expect_refused(const TempDir& dir, const std::string& args, std::initializer_list<std::string> shown) {
  const auto before = dir.entries();
  const kpe_test::CliRun run = kpe_test::run_kpe(dir, "encode " + args + " --device cpu --quiet");
  EXPECT_EQ(run.status, 1) << run.err;
  kpe_test::expect_one_clean_line(run.err);
  for (const std::string& s : shown) EXPECT_NE(run.err.find(s), std::string::npos) << s << " not in " << run.err;
  auto after = dir.entries();
  std::sort(after.begin(), after.end());
  auto expected = before;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(after, expected) << "output left behind";
}

std::string features_with(const TempDir& dir, const std::function<void(test::Features&)>& edit) {
  test::Features f = test::three_sequences();
  edit(f);
  const std::string path = dir.file("x.h5");
  write_features(path, f);
  return path;
}

std::string args(const std::string& weights, const std::string& features, const std::string& out) {
  return "--weights " + weights + " --features " + features + " -o " + out;
}

TEST(EncodeHostile, BadOffsets) {
  TempDir dir;
  const std::string out = dir.file("z.h5");
  std::string x = features_with(dir, [](test::Features&) {});
  test::delete_dataset(x, "offsets");
  expect_refused(dir, args(kWeights, x, out), {x + ": missing dataset '/offsets'"});
  x = features_with(dir, [](test::Features& f) { f.offsets = {2, 2, 5, 6}; });
  expect_refused(dir, args(kWeights, x, out), {x + ": dataset '/offsets' must start at 0, not 2"});
  x = features_with(dir, [](test::Features& f) { f.offsets = {0, 5, 2, 6}; });
  expect_refused(dir, args(kWeights, x, out), {x + ": sequence 'run': dataset '/offsets' decreases (5 then 2)"});
  x = features_with(dir, [](test::Features& f) { f.offsets = {0, 2, 5, 7}; });
  expect_refused(dir, args(kWeights, x, out), {x + ": sequence 'jump'", "entry 7 is beyond the 6 frames of '/x'"});
}

TEST(EncodeHostile, BadRows) {
  TempDir dir;
  const std::string out = dir.file("z.h5");
  std::string x = features_with(dir, [](test::Features& f) {
    f.width = 6;
    f.offsets = {0, 2, 5};
    f.names = {"walk", "run"};
  });
  expect_refused(dir, args(kWeights, x, out), {x + ": dataset '/x' has 6 columns, but the encoder's input_dim is 5"});
  x = features_with(dir, [](test::Features& f) { f.x[27] = std::nanf(""); });
  expect_refused(dir, args(kWeights, x, out),
                 {x + ": dataset '/x' row 5 (sequence 'jump' frame 0) column 2 is nan, not a finite number"});
  x = features_with(dir, [](test::Features& f) { f.x[0] = INFINITY; });
  expect_refused(dir, args(kWeights, x, out), {x + ": dataset '/x' row 0 (sequence 'walk' frame 0) column 0 is inf"});
  // The positional table of 5000 tokens holds 4998 frames after the two tokens.
  x = features_with(dir, [](test::Features& f) {
    f.x.assign(4999 * 5, 0.25f);
    f.offsets = {0, 4999};
    f.names = {"long"};
  });
  expect_refused(dir, args(kWeights, x, out), {x + ": sequence 'long' has 4999 frames", "outside 1..4998"});
}

// Features whose datasets declare a billion values in a few KB: refused in
// one line before anything is read, within what the fixture-sized run costs.
TEST(EncodeHostile, FeaturesDeclaringABillionValuesAreNotRead) {
  TempDir dir;
  constexpr int64_t kPeakBudget = int64_t{200} << 20;
  const auto unwritten = [](const std::string& path, const char* name, std::vector<hsize_t> dims, hid_t type) {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    H5Ldelete(file.get(), name, H5P_DEFAULT);
    std::vector<hsize_t> chunk(dims);
    chunk[0] = 4096;
    const H5Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl.get(), 6);
    H5Handle(H5Dcreate2(file.get(), name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  };
  const std::string out = dir.file("z.h5");
  for (const auto& [name, dims, type, shown] :
       {std::tuple<const char*, std::vector<hsize_t>, hid_t, std::string>{"x", {200000000, 5}, H5T_IEEE_F32LE,
                                                                          "dataset '/x' declares 1000000000 values"},
        {"offsets", {1000000000}, H5T_STD_I64LE, "dataset '/offsets' declares 1000000000 values"}}) {
    const std::string x = features_with(dir, [](test::Features&) {});
    unwritten(x, name, dims, type);
    ASSERT_LT(std::filesystem::file_size(x), 100000u);
    const auto before = dir.entries();
    const kpe_test::MeasuredRun run = kpe_test::measured_kpe_run(
        {"encode", "--weights", kWeights, "--features", x, "-o", out, "--device", "cpu", "--quiet"}, int64_t{3} << 30);
    EXPECT_EQ(run.status, 1) << run.err;
    kpe_test::expect_one_clean_line(run.err);
    EXPECT_NE(run.err.find(x + ": " + shown), std::string::npos) << run.err;
    EXPECT_LT(run.peak_rss, kPeakBudget) << run.err;
    EXPECT_EQ(dir.entries(), before) << "output left behind";
  }
}

// Rows that the file stores compressed (gzip chunks of zeros: 526 MB of
// float32 in about a megabyte) are read a batch at a time: the run's memory
// follows --batch, not what the rows inflate to.
TEST(EncodeHostile, MemoryFollowsTheBatchNotTheFile) {
  TempDir dir;
  constexpr hsize_t kFrames = 500000, kWidth = 263, kChunk = 4096;
  encode::EncoderWeights w = test::tiny_encoder(encode::Architecture::temos);
  w.config.input_dim = kWidth;
  w.tensors["skel_embedding.weight"] = {{4, kWidth}, std::vector<float>(4 * kWidth, 0.01f)};
  const std::string weights = dir.file("w.h5"), x = dir.file("x.h5");
  write_encoder_weights(weights, w);
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fcreate(x.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    const hsize_t dims[2] = {kFrames, kWidth}, chunk[2] = {kChunk, kWidth};
    const H5Handle space(H5Screate_simple(2, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 2, chunk);
    H5Pset_deflate(dcpl.get(), 6);
    const H5Handle rows(H5Dcreate2(file.get(), "x", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    const std::vector<float> zeros(kChunk * kWidth, 0.0f);
    for (hsize_t first = 0; first < kFrames; first += kChunk) {
      const hsize_t count[2] = {std::min(kChunk, kFrames - first), kWidth}, start[2] = {first, 0};
      const H5Handle file_space(H5Dget_space(rows.get()));
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
      const H5Handle memory(H5Screate_simple(2, count, nullptr));
      ASSERT_GE(H5Dwrite(rows.get(), H5T_NATIVE_FLOAT, memory.get(), file_space.get(), H5P_DEFAULT, zeros.data()), 0);
    }
    std::vector<int64_t> offsets;
    for (int64_t o = 0; o <= static_cast<int64_t>(kFrames); o += 100) offsets.push_back(o);
    write_vector_dataset(file.get(), "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, offsets.data(), offsets.size(), x);
  }
  ASSERT_LT(std::filesystem::file_size(x), 8000000u);
  const kpe_test::MeasuredRun run = kpe_test::measured_kpe_run(
      {"encode", "--weights", weights, "--features", x, "-o", dir.file("z.h5"), "--device", "cpu", "--batch", "64",
       "--threads", "2", "--quiet"});
  ASSERT_EQ(run.status, 0) << run.err;
  // 39 MB measured; a run holding the rows whole would pass 526 MB.
  EXPECT_LT(run.peak_rss, int64_t{160} << 20);
}

TEST(EncodeHostile, LabelsForTheClassConditionalEncoder) {
  TempDir dir;
  const std::string out = dir.file("z.h5");
  // The actor fixture's own features without their labels.
  const std::string x = dir.file("x.h5");
  std::filesystem::copy_file(kActor, x);
  test::delete_dataset(x, "labels");
  expect_refused(dir, args(kActor, x, out),
                 {x + ": the encoder is class-conditional (actor, 7 classes) and needs /labels"});
  std::filesystem::remove(x);
  std::filesystem::copy_file(kActor, x);
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(x.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    const H5Handle labels(H5Dopen2(file.get(), "labels", H5P_DEFAULT));
    std::vector<int64_t> values = read_int64_dataset(file.get(), "labels", x);
    values[1] = 7;
    H5Dwrite(labels.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  }
  expect_refused(dir, args(kActor, x, out), {x + ": /labels[1] is 7, outside 0..6"});
}

TEST(EncodeHostile, BadEncoderTensors) {
  TempDir dir;
  const std::string out = dir.file("z.h5"), w = dir.file("w.h5");
  const std::string x = features_with(dir, [](test::Features&) {});
  const auto edited = [&](const std::function<void(hid_t)>& edit) {
    std::filesystem::copy_file(kWeights, w, std::filesystem::copy_options::overwrite_existing);
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(w.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    const H5Handle group(H5Gopen2(file.get(), "encoder", H5P_DEFAULT));
    edit(group.get());
  };
  edited([](hid_t g) { H5Ldelete(g, "seqTransEncoder.layers.1.linear2.bias", H5P_DEFAULT); });
  expect_refused(dir, args(w, x, out), {w + ": encoder tensor seqTransEncoder.layers.1.linear2.bias is missing"});
  edited([&](hid_t g) {
    H5Ldelete(g, "mu_token", H5P_DEFAULT);
    const std::vector<float> values(33, 0.5f);
    write_float_array(g, "mu_token", {33}, values.data(), w);
  });
  expect_refused(dir, args(w, x, out), {w + ": encoder tensor mu_token has shape [33], expected [32] from the attributes"});
  edited([&](hid_t g) {
    const std::vector<float> values(4, 0.5f);
    write_float_array(g, "emb_token", {4}, values.data(), w);
  });
  expect_refused(dir, args(w, x, out), {w + ": encoder tensor emb_token is not part of this encoder"});
  // A decoder-only weights file.
  expect_refused(dir, args(KPE_DECODE_FIXTURES "/d32_h1_l1_relu_post.h5", x, out),
                 {"d32_h1_l1_relu_post.h5: missing group /encoder (not a weights file)"});
}

TEST(EncodeHostile, OutputsThatAreInputsOrExist) {
  TempDir dir;
  const std::string x = features_with(dir, [](test::Features&) {});
  expect_refused(dir, args(kWeights, x, x), {x + ": is the input"});
  const std::string w = dir.file("w.h5");
  std::filesystem::copy_file(kWeights, w);
  expect_refused(dir, args(w, x, w), {w + ": is the input"});

  const std::string out = dir.file("z.h5");
  { std::ofstream(out) << "keep me"; }
  expect_refused(dir, args(kWeights, x, out), {out + ": output exists (use --force to overwrite)"});
  EXPECT_EQ(kpe_test::slurp(out), "keep me");
  const kpe_test::CliRun forced = kpe_test::run_kpe(dir, "encode " + args(kWeights, x, out) + " --device cpu --force");
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_NE(forced.out.find(out + ": 3 sequences, 6 frames on cpu"), std::string::npos) << forced.out;
}

}  // namespace
}  // namespace kpe
