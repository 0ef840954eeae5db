// `kpe import` on files crafted for their counts, depths and sizes rather
// than their bytes: a BVH Frames count whose values overflow a size, a
// hierarchy 40,000 joints deep, 300,000 End Sites, an .npz member that
// inflates a thousand times, a Frame Time of 1e-320 s, and the spellings of
// a BVH that editors write (a byte order mark, old Mac line ends). Each
// fails in one clean line naming the file and the item with nothing left
// behind, or imports as its plain twin does, within a peak-memory budget.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "host/hdf5/corpus_file.h"
#include "engine/import/npz_arrays.h"
#include "tests/host/cli/hostile_input_support.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"

namespace kpe {
namespace {

constexpr int64_t kMiB = int64_t{1} << 20;

using kpe_test::bvh_with;
using kpe_test::expect_import_fails;
using kpe_test::MeasuredRun;
using kpe_test::TempDir;

// synthetic_bvh's 48 channels: a Frames count of 2^64 / 48 + 1 makes
// frames x channels 2^64 + 32, which wraps to 32 values.
TEST(CliHostileSizes, BvhFramesTimesChannelsThatOverflowIsRefused) {
  expect_import_fails("wrap.bvh", bvh_with("Frames: 2", "Frames: 384307168202282326"),
                      {":98: Frames: 384307168202282326 is more frames than the", "bytes after it can hold"}, "",
                      64 * kMiB);
}

// `kpe import FILE` succeeds with nothing on stderr under `peak_budget`;
// returns the corpus it wrote.
CorpusData imported(const TempDir& dir, const std::string& name, const std::string& bvh, int64_t peak_budget) {
  SCOPED_TRACE(name);
  const std::filesystem::path file = dir.path() / name;
  kpe_test::write_file(file, bvh);
  const std::string corpus = dir.file(name + ".h5");
  const MeasuredRun run = kpe_test::measured_kpe_run({"import", file.string(), "-o", corpus, "-q"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_LT(run.peak_rss, peak_budget) << "peak RSS " << (run.peak_rss >> 20) << " MiB";
  return std::filesystem::exists(corpus) ? read_corpus(corpus) : CorpusData{};
}

// synthetic_bvh with `joints` joints of zero offset and rotation chained
// between Neck and Head: Head hangs 40,000 joints deep, where it was.
std::string bvh_nested(int joints) {
  std::string open, close, zeros;
  for (int d = 0; d < joints; ++d) {
    open += "JOINT chain" + std::to_string(d) + "\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
    close += "}\n";
    zeros += " 0 0 0";
  }
  std::string text = kpe_test::synthetic_bvh();
  const size_t head = text.find("    JOINT Head");
  const size_t head_end = text.find("    JOINT LeftShoulder");
  text.insert(head_end, close);
  text.insert(head, open);
  // Neck's channels end at column 27: the chain's come after them.
  for (size_t line = text.find("Frame Time:"); (line = text.find('\n', line)) != std::string::npos && line + 1 < text.size();) {
    size_t at = line + 1;
    for (int column = 0; column < 27; ++column) at = text.find(' ', at) + 1;
    text.insert(at - 1, zeros);
    line = at + zeros.size();
  }
  return text;
}

TEST(CliHostileSizes, BvhNested40000DeepImportsAsItsFlatTwin) {
  TempDir dir;
  const std::string deep = bvh_nested(40000);
  ASSERT_GT(deep.size(), 2'500'000u);
  const CorpusData flat = imported(dir, "flat.bvh", kpe_test::synthetic_bvh(), 200 * kMiB);
  const CorpusData nested = imported(dir, "deep.bvh", deep, 200 * kMiB);
  ASSERT_FALSE(flat.joints.empty());
  EXPECT_EQ(nested.joints, flat.joints);
  EXPECT_EQ(nested.skeleton, flat.skeleton);
}

// 300,000 End Sites on the hips (a joint may carry any number): 9 MB of
// hierarchy, of which the 15 KP joints are kept and computed.
TEST(CliHostileSizes, BvhWith300000EndSitesImportsAsItsTwinInBoundedMemory) {
  TempDir dir;
  std::string sites;
  for (int s = 0; s < 300000; ++s) sites += "  End Site\n  {\n    OFFSET 0 0 0\n  }\n";
  const std::string text = bvh_with("  JOINT LeftHip\n", sites + "  JOINT LeftHip\n");
  const CorpusData flat = imported(dir, "flat.bvh", kpe_test::synthetic_bvh(), 200 * kMiB);
  const CorpusData many = imported(dir, "sites.bvh", text, 200 * kMiB);
  ASSERT_FALSE(flat.joints.empty());
  EXPECT_EQ(many.joints, flat.joints);
}

TEST(CliHostileSizes, BvhFrameTimeOfAnInfiniteRateIsRefusedAtTheSource) {
  expect_import_fails("tiny.bvh", bvh_with("Frame Time: 0.0333333", "Frame Time: 1e-320"),
                      {":99: Frame Time: 1e-320 s is inf frames per second, outside the 0.001 to 10000 kpe reads"});
  expect_import_fails("huge.bvh", bvh_with("Frame Time: 0.0333333", "Frame Time: 1e300"),
                      {":99: Frame Time: 1e300 s is 1e-300 frames per second"});
}

// A finite rate far below the lowest accepted: the resampled length it
// would give is written short (it was 302 digits).
TEST(CliHostileSizes, TinyFpsIsRefusedWithShortNumbers) {
  const std::string err = expect_import_fails("slow.bvh", kpe_test::synthetic_bvh(),
                                              {"fps 1e-300 is below the lowest rate accepted, 1 fps",
                                               "resampling its 2 frames to 30 fps would make 3e+301"},
                                              "--fps 1e-300");
  EXPECT_LT(err.size(), 300u) << err;
}

TEST(CliHostileSizes, FpsOptionMustBeAFinitePositiveNumber) {
  for (const std::string fps : {"inf", "nan", "0", "-30", "-inf"}) {
    SCOPED_TRACE(fps);
    TempDir dir;
    kpe_test::write_file(dir.path() / "a.bvh", kpe_test::synthetic_bvh());
    const auto before = dir.entries();
    const kpe_test::CliRun run = kpe_test::run_kpe(dir, "import " + dir.file("a.bvh") + " -o " + dir.file("c.h5") + " --fps " + fps);
    EXPECT_NE(run.status, 0);
    const std::string first = run.err.substr(0, run.err.find('\n') + 1);
    kpe_test::expect_one_clean_line(first);
    EXPECT_NE(first.find("--fps"), std::string::npos) << run.err;
    EXPECT_NE(first.find("must be a finite number > 0, not " + fps), std::string::npos) << run.err;
    EXPECT_EQ(dir.entries().size(), before.size());
  }
}

// A byte order mark, and CR-only line ends (old Mac files): read as the
// plain file is, and the line numbers of errors count CR-only lines.
TEST(CliHostileSizes, BvhWithAByteOrderMarkOrCrLineEndsImportsAsThePlainFile) {
  TempDir dir;
  const std::string plain = kpe_test::synthetic_bvh();
  std::string cr = plain;
  for (char& c : cr)
    if (c == '\n') c = '\r';
  const CorpusData expected = imported(dir, "plain.bvh", plain, 200 * kMiB);
  ASSERT_FALSE(expected.joints.empty());
  EXPECT_EQ(imported(dir, "bom.bvh", "\xEF\xBB\xBF" + plain, 200 * kMiB).joints, expected.joints);
  EXPECT_EQ(imported(dir, "cr.bvh", cr, 200 * kMiB).joints, expected.joints);
  std::string truncated = kpe_test::synthetic_bvh(3);
  for (char& c : truncated)
    if (c == '\n') c = '\r';
  expect_import_fails("cr_truncated.bvh", truncated, {":102: truncated: 2 frame lines of the 3 that Frames: declares"});
}

// 2^32 + 22 joints of no frames: cut to an int it was 22, which the
// humanml3d skeleton takes.
TEST(CliHostileSizes, NpyJointCountBeyondAnIntIsRefused) {
  expect_import_fails("wide.npy",
                      kpe_test::npy_header("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 4294967318, 3), }"),
                      {"joints of shape [0, 4294967318, 3]: more joints than kpe indexes"},
                      "--format npy --skeleton humanml3d");
}

// An .npy member of `bytes` zero bytes after its header, deflated by zlib
// a piece at a time (the test never holds it inflated), in a zip written by
// hand: local header, data, central directory.
std::string zip_bomb(const std::string& member, uint64_t zero_bytes) {
  const std::string header = kpe_test::npy_header(
      "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(zero_bytes / (4 * 66)) + ", 22, 3), }");
  const uint64_t size = header.size() + zero_bytes / (4 * 66) * 4 * 66;
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 9, Z_DEFLATED, -15, 9, Z_DEFAULT_STRATEGY), Z_OK);
  std::string packed;
  uLong crc = crc32(0, nullptr, 0);
  const std::vector<unsigned char> zeros(1 << 20, 0);
  std::vector<unsigned char> out(1 << 16);
  auto pump = [&](const unsigned char* data, size_t n, int flush) {
    z.next_in = const_cast<unsigned char*>(data);
    z.avail_in = static_cast<uInt>(n);
    do {
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      deflate(&z, flush);
      packed.append(reinterpret_cast<const char*>(out.data()), out.size() - z.avail_out);
    } while (z.avail_out == 0 || (flush == Z_FINISH && z.avail_in != 0));
  };
  pump(reinterpret_cast<const unsigned char*>(header.data()), header.size(), Z_NO_FLUSH);
  crc = crc32(crc, reinterpret_cast<const Bytef*>(header.data()), static_cast<uInt>(header.size()));
  for (uint64_t left = size - header.size(); left > 0;) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(left, zeros.size()));
    pump(zeros.data(), n, Z_NO_FLUSH);
    crc = crc32(crc, zeros.data(), static_cast<uInt>(n));
    left -= n;
  }
  pump(nullptr, 0, Z_FINISH);
  deflateEnd(&z);
  auto u16 = [](std::string& s, uint32_t v) { s += char(v & 0xff), s += char(v >> 8 & 0xff); };
  auto u32 = [&](std::string& s, uint32_t v) { u16(s, v & 0xffff), u16(s, v >> 16); };
  std::string zip;
  u32(zip, 0x04034b50), u16(zip, 20), u16(zip, 0), u16(zip, 8), u32(zip, 0), u32(zip, static_cast<uint32_t>(crc));
  u32(zip, static_cast<uint32_t>(packed.size())), u32(zip, static_cast<uint32_t>(size));
  u16(zip, static_cast<uint32_t>(member.size())), u16(zip, 0);
  zip += member + packed;
  const auto directory = static_cast<uint32_t>(zip.size());
  u32(zip, 0x02014b50), u16(zip, 20), u16(zip, 20), u16(zip, 0), u16(zip, 8), u32(zip, 0);
  u32(zip, static_cast<uint32_t>(crc)), u32(zip, static_cast<uint32_t>(packed.size())), u32(zip, static_cast<uint32_t>(size));
  u16(zip, static_cast<uint32_t>(member.size())), u16(zip, 0), u16(zip, 0), u16(zip, 0), u16(zip, 0), u32(zip, 0), u32(zip, 0);
  zip += member;
  const auto directory_size = static_cast<uint32_t>(zip.size()) - directory;
  u32(zip, 0x06054b50), u16(zip, 0), u16(zip, 0), u16(zip, 1), u16(zip, 1), u32(zip, directory_size), u32(zip, directory);
  u16(zip, 0);
  return zip;
}

// 256 MB of zeros deflate to about 250 KB: the member is refused before it
// is inflated, in one line that states the bound.
TEST(CliHostileSizes, NpzMemberThatInflatesPastTheBoundIsRefused) {
  const std::string bomb = zip_bomb("joints.npy", uint64_t{256} << 20);
  ASSERT_LT(bomb.size(), 1u << 20);
  ASSERT_LT(bomb.size() * kNpzInflationRatio, kNpzInflationFloorBytes);
  expect_import_fails("bomb.npz", bomb,
                      {"member 'joints.npy': inflates to 256.0 MiB", "beyond the 64 MiB that the members of an .npz of",
                       "may inflate to in all (64 times its size, at least 64 MiB)"},
                      "--format npy", 64 * kMiB);
}

// Under the bound a compressed member still imports, inflating as it is
// read (zeros, no body: --no-sanity).
TEST(CliHostileSizes, NpzMemberUnderTheBoundImports) {
  TempDir dir;
  const std::filesystem::path file = dir.path() / "zeros.npz";
  kpe_test::write_file(file, zip_bomb("joints.npy", uint64_t{32} << 20));
  const std::string corpus = dir.file("c.h5");
  const MeasuredRun run =
      kpe_test::measured_kpe_run({"import", file.string(), "-o", corpus, "-q", "--format", "npy", "--no-sanity"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(read_corpus(corpus).joints.size(), (uint64_t{32} << 20) / (4 * 66) * 66);
}

}  // namespace
}  // namespace kpe
