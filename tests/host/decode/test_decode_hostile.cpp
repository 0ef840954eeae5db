// `kpe decode` on crafted inputs and hostile outputs: weights and latents
// whose datasets declare a billion values in a few KB are refused in one
// line before anything is read; latents holding one name twice are refused
// before a corpus is written; a full disk (RLIMIT_FSIZE) and a name too long
// for the filesystem are one line naming the output, with nothing left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "host/decode/decoder_file.h"
#include "host/decode/latents_file.h"
#include "host/hdf5/h5.h"
#include "tests/support/cli_support.h"
#include "tests/support/peak_memory_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;

const std::string kFixtures = KPE_DECODE_FIXTURES;
const std::string kRawFixture = kFixtures + "/d32_h1_l1_relu_post.h5";  // d_model 32, output_dim 7
const std::string kHml3dFixture = kFixtures + "/d256_h4_l1_ff1024_gelu_post_hml3d.h5";

// What a crafted input may cost kpe in all: the binary, its libraries and the
// fixture-sized decoder. The runs that read the declared values took 4 GB.
constexpr int64_t kPeakBudget = int64_t{200} << 20;
// The address space a run gets, so that a run that would read the declared
// values fails quickly instead of taking the machine's memory.
constexpr int64_t kAddressSpace = int64_t{3} << 30;

// Replaces (or adds) dataset `name` of `group` in `path` by a deflated,
// chunked dataset of `type` and shape `dims` whose chunks are never written:
// a few hundred bytes that declare every value.
void put_unwritten_dataset(const std::string& path, const std::string& group, const std::string& name,
                           const std::vector<hsize_t>& dims, hid_t type = H5T_IEEE_F32LE) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  ASSERT_TRUE(file.valid()) << path;
  const H5Handle loc(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT));
  if (has_link(loc.get(), name)) {
    ASSERT_GE(H5Ldelete(loc.get(), name.c_str(), H5P_DEFAULT), 0);
  }
  std::vector<hsize_t> chunk(dims);
  chunk[0] = std::min<hsize_t>(dims[0], 4096);
  const H5Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  H5Pset_deflate(dcpl.get(), 6);
  const H5Handle dataset(
      H5Dcreate2(loc.get(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  ASSERT_TRUE(dataset.valid()) << name;
}

void set_number_attribute(const std::string& path, const std::string& name, double value) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  const H5Handle group(H5Gopen2(file.get(), "decoder", H5P_DEFAULT));
  if (has_attribute(group.get(), name)) H5Adelete(group.get(), name.c_str());
  write_double_attribute(group.get(), name, value, path);
}

// The raw fixture's weights alone, in a file of their own.
std::string weights_copy(const TempDir& dir) {
  const std::string path = dir.file("w.h5");
  write_decoder_weights(path, read_decoder_weights(kRawFixture));
  return path;
}

// `kpe decode` of these inputs fails with one line holding every one of
// `shown`, within kPeakBudget, leaving nothing in `dir` but its inputs.
void expect_decode_refused(const TempDir& dir, const std::string& weights, const std::string& latents,
                           std::initializer_list<std::string> shown, const std::string& extra = "") {
  const auto before = dir.entries();
  std::vector<std::string> args{"decode", "--weights", weights, "--latents", latents, "-o", dir.file("out.h5"),
                                "--device", "cpu", "--threads", "2", "--quiet"};
  if (!extra.empty()) args.push_back(extra);
  const kpe_test::MeasuredRun run = kpe_test::measured_kpe_run(args, kAddressSpace);
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  for (const std::string& s : shown) EXPECT_NE(run.err.find(s), std::string::npos) << s << " not in " << run.err;
  EXPECT_LT(run.peak_rss, kPeakBudget) << run.err;
  EXPECT_EQ(dir.entries(), before) << "output left behind";
}

TEST(DecodeHostile, TensorsDeclaringABillionValuesAreNotRead) {
  TempDir dir;
  // Of a shape the attributes do not give: refused on its shape.
  std::string weights = weights_copy(dir);
  put_unwritten_dataset(weights, "decoder", "finallayer.weight", {1000000000});
  ASSERT_LT(std::filesystem::file_size(weights), 100000u);
  expect_decode_refused(dir, weights, kRawFixture,
                        {weights + ":", "finallayer.weight", "[1000000000]", "expected [7, 32]"});
  // Of the shape the attributes give, but not stored: output_dim 31,250,000
  // makes finallayer.weight [31250000, 32] 1e9 values; finallayer.bias,
  // 31,250,000 of them, is read first (in name order).
  weights = weights_copy(dir);
  set_number_attribute(weights, "output_dim", 31250000);
  put_unwritten_dataset(weights, "decoder", "finallayer.bias", {31250000});
  put_unwritten_dataset(weights, "decoder", "finallayer.weight", {31250000, 32});
  expect_decode_refused(dir, weights, kRawFixture,
                        {weights + ":", "finallayer.bias", "declares 31250000 values", "stores 0"});
}

// A tensor of the shape the attributes give, stored as gzip chunks of one
// value (allocated early, so the file holds them): 125 MB of float32 in a
// file of a few hundred kilobytes, refused before it is read.
TEST(DecodeHostile, TensorsThatInflateFarBeyondWhatTheFileStoresAreNotRead) {
  TempDir dir;
  const std::string weights = weights_copy(dir);
  set_number_attribute(weights, "output_dim", 31250000);
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(weights.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    const H5Handle group(H5Gopen2(file.get(), "decoder", H5P_DEFAULT));
    ASSERT_GE(H5Ldelete(group.get(), "finallayer.bias", H5P_DEFAULT), 0);
    const hsize_t dims[1] = {31250000}, chunk[1] = {1 << 20};
    const float fill = 0.25f;
    const H5Handle space(H5Screate_simple(1, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 1, chunk);
    H5Pset_deflate(dcpl.get(), 9);
    H5Pset_fill_value(dcpl.get(), H5T_NATIVE_FLOAT, &fill);
    H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_EARLY);
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC);
    const H5Handle bias(H5Dcreate2(group.get(), "finallayer.bias", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                                   dcpl.get(), H5P_DEFAULT));
    ASSERT_TRUE(bias.valid());
  }
  put_unwritten_dataset(weights, "decoder", "finallayer.weight", {31250000, 32});
  ASSERT_LT(std::filesystem::file_size(weights), 2000000u);
  expect_decode_refused(dir, weights, kRawFixture,
                        {weights + ":", "dataset 'finallayer.bias' inflates to 119.2 MiB", "more than the 64 times"});
}

TEST(DecodeHostile, LatentsDeclaringABillionValuesAreNotRead) {
  TempDir dir;
  const std::string latents = dir.file("z.h5");
  write_latents(latents, {32, std::vector<float>(64, 0.5f), {3, 4}, {}, {}});
  // /z of the decoder's width whose rows the file never stores.
  put_unwritten_dataset(latents, "/", "z", {31250000, 32});
  put_unwritten_dataset(latents, "/", "lengths", {31250000}, H5T_STD_I64LE);
  expect_decode_refused(dir, kRawFixture, latents, {latents + ":", "/z", "declares", "stores 0"});
  // /lengths declaring more entries than /z has rows: refused on its shape.
  write_latents(latents, {32, std::vector<float>(64, 0.5f), {3, 4}, {}, {}});
  put_unwritten_dataset(latents, "/", "lengths", {1000000000}, H5T_STD_I64LE);
  expect_decode_refused(dir, kRawFixture, latents, {latents + ":", "/lengths", "[2]"});
}

TEST(DecodeHostile, ToCorpusRefusesLatentsNamingOneSequenceTwice) {
  TempDir dir;
  const decode::DecoderWeights weights = read_decoder_weights(kHml3dFixture);
  const std::string latents = dir.file("z.h5");
  const int d = weights.config.d_model;
  write_latents(latents, {d, std::vector<float>(3 * d, 0.1f), {20, 20, 20}, {"a", "b", "a"}, {}});
  expect_decode_refused(dir, kHml3dFixture, latents, {latents + ":", "'/names'", "'a' is there twice"},
                        "--to-corpus");
}

// The temporary file is not what the user asked for: a write that fails
// (here past RLIMIT_FSIZE, which fails as a full disk does once SIGXFSZ is
// ignored) names the output.
TEST(DecodeHostile, AFailedWriteNamesTheOutputNotItsTemporaryFile) {
  TempDir dir;
  const std::string latents = dir.file("z.h5");
  // 4 x 5,000 frames of 7 float32 outputs: 560 KB, past the 64 KB limit.
  write_latents(latents, {32, std::vector<float>(4 * 32, 0.1f), {5000, 5000, 5000, 5000}, {}, {}});
  const auto before = dir.entries();
  const std::string out = dir.file("out.h5");
  const kpe_test::CliRun run = kpe_test::run_kpe(
      dir, "decode --weights " + kRawFixture + " --latents " + latents + " -o " + out + " --device cpu --quiet",
      "ulimit -f 64; trap '' XFSZ");
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find(out + ":"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("kpe-tmp"), std::string::npos) << run.err;
  EXPECT_EQ(dir.entries(), before) << "output left behind";
}

}  // namespace
}  // namespace kpe
