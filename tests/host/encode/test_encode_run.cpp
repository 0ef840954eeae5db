// `kpe encode` as a user runs it: on every PyTorch fixture its /mu and
// /logvar are the reference classes' (within 1e-4), its output is a latents
// file that `kpe decode` turns into the PyTorch VAE's reconstruction, a
// decoded file re-encodes, and any batch size gives the same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/encode/encoder.h"
#include "host/decode/decode_output.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/engine/encode/encoder_fixtures.h"
#include "tests/host/encode/features_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"
#include "tests/support/terminal_run.h"
#include "tests/support/test_hdf5_support.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;
using test::file_array;
using test::first_mismatch;

const std::string kFixtures = KPE_ENCODE_FIXTURES;
const std::string kTemosVae = kFixtures + "/temos_d64_h4_l3_ff96_gelu_post_vae.h5";
const std::string kMldVae = kFixtures + "/mld_d32_h2_l3_ff64_relu_post_vae.h5";

// `kpe encode` of a fixture (weights and features at once) to `out`.
kpe_test::CliRun encode(const TempDir& dir, const std::string& fixture, const std::string& out,
                        const std::string& extra = "--device cpu") {
  return kpe_test::run_kpe(dir, "encode --weights " + fixture + " --features " + fixture + " -o " + out +
                                    " --quiet " + extra);
}

std::vector<int64_t> int64_array(const std::string& path, const std::string& name) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  return has_link(file.get(), name) ? read_int64_dataset(file.get(), name, path) : std::vector<int64_t>();
}

std::vector<std::string> string_array(const std::string& path, const std::string& name) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  return read_string_dataset(file.get(), name, path, nullptr);
}

void expect_matches_pytorch(const std::string& fixture, const std::string& out) {
  EXPECT_EQ(first_mismatch(file_array(out, "mu").values, file_array(fixture, "expected_mu").values), -1) << fixture;
  EXPECT_EQ(first_mismatch(file_array(out, "logvar").values, file_array(fixture, "expected_logvar").values), -1)
      << fixture;
  EXPECT_EQ(file_array(out, "z").values, file_array(out, "mu").values) << fixture;
  const std::vector<int64_t> offsets = int64_array(fixture, "offsets");
  std::vector<int64_t> lengths;
  for (size_t s = 0; s + 1 < offsets.size(); ++s) lengths.push_back(offsets[s + 1] - offsets[s]);
  EXPECT_EQ(int64_array(out, "lengths"), lengths) << fixture;
  EXPECT_EQ(string_array(out, "names"), string_array(fixture, "names")) << fixture;
  EXPECT_EQ(int64_array(out, "y"), int64_array(fixture, "labels")) << fixture;
}

class EncodeFixture : public ::testing::TestWithParam<std::string> {};

TEST_P(EncodeFixture, CpuMatchesPyTorch) {
  TempDir dir;
  const std::string out = dir.file("z.h5");
  const kpe_test::CliRun run = encode(dir, GetParam(), out);
  ASSERT_EQ(run.status, 0) << run.err;
  expect_matches_pytorch(GetParam(), out);
  // Batches of 2 and of 1: the same bytes (a sequence's mu does not depend on the batch).
  for (const char* batch : {"--batch 2", "--batch 1"}) {
    const std::string again = dir.file(std::string("z") + batch[8] + ".h5");
    ASSERT_EQ(encode(dir, GetParam(), again, std::string("--device cpu ") + batch).status, 0);
    EXPECT_EQ(file_array(again, "mu").values, file_array(out, "mu").values) << batch;
    EXPECT_EQ(file_array(again, "logvar").values, file_array(out, "logvar").values) << batch;
  }
}

TEST_P(EncodeFixture, VulkanMatchesPyTorch) {
  KPE_REQUIRE_VULKAN();
  TempDir dir;
  const std::string out = dir.file("z.h5");
  const kpe_test::CliRun run = encode(dir, GetParam(), out, "--device vulkan --batch 3");
  ASSERT_EQ(run.status, 0) << run.err;
  expect_matches_pytorch(GetParam(), out);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, EncodeFixture, ::testing::ValuesIn(test::encoder_fixture_paths()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return std::filesystem::path(info.param).stem().string();
                         });

// Encode, then `kpe decode --latents` the output with the VAE's own decoder:
// the PyTorch VAE's decoder run on mu.
TEST(EncodeThenDecode, ReconstructsAsTheVae) {
  for (const std::string& fixture : {kTemosVae, kMldVae}) {
    TempDir dir;
    const std::string z = dir.file("z.h5"), out = dir.file("out.h5");
    ASSERT_EQ(encode(dir, fixture, z).status, 0) << fixture;
    const kpe_test::CliRun run = kpe_test::run_kpe(
        dir, "decode --weights " + fixture + " --latents " + z + " -o " + out + " --device cpu --quiet");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(first_mismatch(file_array(out, "out").values, file_array(fixture, "expected_reconstruction").values),
              -1)
        << fixture;
    EXPECT_EQ(string_array(out, "names"), string_array(fixture, "names")) << fixture;
  }
}

// What `kpe decode` writes re-encodes: its /out, /offsets and /names give
// the bytes the same rows give as /x.
TEST(EncodeThenDecode, ADecodedFileReencodes) {
  TempDir dir;
  const std::string z = dir.file("z.h5"), decoded = dir.file("decoded.h5");
  ASSERT_EQ(encode(dir, kTemosVae, z).status, 0);
  ASSERT_EQ(kpe_test::run_kpe(dir, "decode --weights " + kTemosVae + " --latents " + z + " -o " + decoded +
                                       " --device cpu --quiet")
                .status,
            0);
  const std::string again = dir.file("again.h5");
  const kpe_test::CliRun run = kpe_test::run_kpe(
      dir, "encode --weights " + kTemosVae + " --features " + decoded + " -o " + again + " --device cpu --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  test::Features rows;
  rows.x = file_array(decoded, "out").values;
  rows.width = static_cast<int>(file_array(decoded, "out").shape[1]);
  rows.offsets = int64_array(decoded, "offsets");
  rows.names = string_array(decoded, "names");
  const std::string x = dir.file("x.h5"), from_x = dir.file("from_x.h5");
  write_features(x, rows);
  ASSERT_EQ(kpe_test::run_kpe(dir, "encode --weights " + kTemosVae + " --features " + x + " -o " + from_x +
                                       " --device cpu --quiet")
                .status,
            0);
  EXPECT_EQ(file_array(again, "mu").values, file_array(from_x, "mu").values);
  EXPECT_EQ(string_array(again, "names"), rows.names);
}

// A progress bar on a terminal, counting frames; none with --quiet or off one.
TEST(EncodeProgress, DrawnOnATerminalOnly) {
  TempDir dir;
  const std::string fixture = kFixtures + "/temos_d32_h1_l2_ff48_gelu_pre.h5";
  const std::string frames = std::to_string(int64_array(fixture, "offsets").back());
  const std::string args = "encode --weights " + fixture + " --features " + fixture + " --device cpu -o ";
  const kpe_test::CliRun bar = kpe_test::run_kpe_on_terminal(dir, args + dir.file("a.h5"));
  ASSERT_EQ(bar.status, 0) << bar.err;
  EXPECT_NE(bar.err.find("\rencode ["), std::string::npos) << bar.err;
  EXPECT_NE(bar.err.find(frames + "/" + frames + " frames"), std::string::npos) << bar.err;
  const kpe_test::CliRun quiet = kpe_test::run_kpe_on_terminal(dir, args + dir.file("b.h5") + " --quiet");
  EXPECT_EQ(quiet.err, "");
  const kpe_test::CliRun piped = kpe_test::run_kpe(dir, args + dir.file("c.h5"));
  EXPECT_EQ(piped.err, "");
}

}  // namespace
}  // namespace kpe
