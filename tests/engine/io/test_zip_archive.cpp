// ZipArchive on archives written here with libzip itself (stored and
// deflated members), damaged copies of them, and .npz files written by
// NumPy (skipped without /usr/bin/python3 and NumPy).
#include <gtest/gtest.h>
#include <unistd.h>
#include <zip.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "tests/support/error_message.h"
#include "engine/io/byte_reader.h"
#include "engine/io/npy.h"
#include "engine/io/zip_archive.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/numpy_python.h"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

struct Member {
  std::string name;
  Bytes bytes;
  zip_int32_t method;  // ZIP_CM_STORE or ZIP_CM_DEFLATE
};

class ZipArchiveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("kpe_zip_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

void write_zip(const fs::path& path, const std::vector<Member>& members) {
  int code = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  ASSERT_NE(z, nullptr) << code;
  for (const Member& m : members) {
    zip_source_t* src = zip_source_buffer(z, m.bytes.data(), m.bytes.size(), 0);
    ASSERT_NE(src, nullptr);
    const zip_int64_t index = zip_file_add(z, m.name.c_str(), src, ZIP_FL_ENC_UTF_8);
    ASSERT_GE(index, 0) << zip_strerror(z);
    ASSERT_EQ(zip_set_file_compression(z, static_cast<zip_uint64_t>(index), m.method, 0), 0);
  }
  ASSERT_EQ(zip_close(z), 0) << zip_strerror(z);
}

Bytes file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Compressible (a repeating ramp) but not uniform.
Bytes pattern(size_t n, int seed) {
  Bytes b(n);
  for (size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>((i * 7 + seed) % 251);
  return b;
}

void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  for (const std::string& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' in: " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// Offset of the first occurrence of a 4-byte signature.
size_t find_signature(const Bytes& b, const char* sig) {
  for (size_t i = 0; i + 4 <= b.size(); ++i)
    if (std::equal(sig, sig + 4, b.begin() + i)) return i;
  return std::string::npos;
}

const std::vector<Member> kMembers = {
    {"poses.npy", pattern(100000, 1), ZIP_CM_DEFLATE},
    {"trans.npy", pattern(3001, 2), ZIP_CM_STORE},
    {"empty.npy", {}, ZIP_CM_STORE},
    {"dir/betas.npy", pattern(64, 3), ZIP_CM_DEFLATE},
};

TEST_F(ZipArchiveTest, ListsAndReadsStoredAndDeflatedMembers) {
  const fs::path path = dir_ / "a.npz";
  write_zip(path, kMembers);
  const kpe::ZipArchive zip(path);
  EXPECT_EQ(zip.member_names(), (std::vector<std::string>{"poses.npy", "trans.npy", "empty.npy", "dir/betas.npy"}));
  for (const Member& m : kMembers) {
    EXPECT_TRUE(zip.has_member(m.name));
    EXPECT_EQ(zip.read(m.name, m.bytes.size()), m.bytes) << m.name;
  }
  EXPECT_FALSE(zip.has_member("betas.npy"));
  // The deflated member really is compressed in the file.
  EXPECT_LT(fs::file_size(path), 100000u);
}

TEST_F(ZipArchiveTest, MissingFileAndMember) {
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::ZipArchive zip(dir_ / "absent.npz"); }), {"absent.npz"});
  write_zip(dir_ / "a.npz", kMembers);
  const kpe::ZipArchive zip(dir_ / "a.npz");
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { zip.read("gender.npy", 1 << 20); }), {"a.npz", "gender.npy", "no such member"});
}

TEST_F(ZipArchiveTest, MemberOverTheLimit) {
  write_zip(dir_ / "a.npz", kMembers);
  const kpe::ZipArchive zip(dir_ / "a.npz");
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { zip.read("poses.npy", 99999); }), {"a.npz", "poses.npy", "100000", "99999"});
  EXPECT_EQ(zip.read("poses.npy", 100000).size(), 100000u);
}

TEST_F(ZipArchiveTest, NotAZip) {
  write_bytes(dir_ / "text.npz", Bytes{'h', 'e', 'l', 'l', 'o', '\n'});
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::ZipArchive zip(dir_ / "text.npz"); }), {"text.npz", "zip"});
}

TEST_F(ZipArchiveTest, TruncatedZip) {
  write_zip(dir_ / "a.npz", kMembers);
  const Bytes whole = file_bytes(dir_ / "a.npz");
  for (size_t keep : {whole.size() - 10, whole.size() / 2, size_t{30}}) {
    write_bytes(dir_ / "cut.npz", Bytes(whole.begin(), whole.begin() + keep));
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::ZipArchive zip(dir_ / "cut.npz"); }), {"cut.npz"});
  }
}

TEST_F(ZipArchiveTest, FlippedCentralDirectory) {
  write_zip(dir_ / "a.npz", kMembers);
  const Bytes whole = file_bytes(dir_ / "a.npz");
  const size_t central = find_signature(whole, "PK\x01\x02");
  ASSERT_NE(central, std::string::npos);
  // The central-directory signature, then a local header offset pointing
  // elsewhere (offset 42 of the entry).
  for (size_t at : {central, central + 42}) {
    Bytes bad = whole;
    bad[at] ^= 0xff;
    bad[at + 1] ^= 0xff;
    write_bytes(dir_ / "bad.npz", bad);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] {
                      kpe::ZipArchive zip(dir_ / "bad.npz");
                      for (const Member& m : kMembers) zip.read(m.name, 1 << 20);
                    }),
                    {"bad.npz"});
  }
}

TEST_F(ZipArchiveTest, CorruptDeflatedData) {
  write_zip(dir_ / "a.npz", kMembers);
  Bytes bad = file_bytes(dir_ / "a.npz");
  // The middle of poses.npy's compressed stream, the first member's data.
  const size_t data = 30 + std::string("poses.npy").size();
  for (size_t i = data + 40; i < data + 60; ++i) bad[i] ^= 0x5a;
  write_bytes(dir_ / "bad.npz", bad);
  const kpe::ZipArchive zip(dir_ / "bad.npz");  // the structure is intact
  EXPECT_EQ(zip.read("trans.npy", 1 << 20), kMembers[1].bytes);
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { zip.read("poses.npy", 1 << 20); }), {"bad.npz", "poses.npy", "corrupt"});
}

// A member read through open() inflates as it is read: in pieces of any
// size it is the member, its size() is the stated size, and its errors name
// the archive and the member.
TEST_F(ZipArchiveTest, MemberReaderInflatesPieceByPiece) {
  write_zip(dir_ / "a.npz", kMembers);
  const kpe::ZipArchive zip(dir_ / "a.npz");
  EXPECT_EQ(zip.member_size("poses.npy"), 100000u);
  const std::unique_ptr<kpe::ByteReader> member = zip.open("poses.npy", 100000);
  EXPECT_EQ(member->size(), 100000u);
  expect_mentions(member->name(), {"a.npz", "poses.npy"});
  Bytes read;
  std::vector<std::byte> piece(777);
  for (size_t got; (got = member->read(piece)) > 0;)
    for (size_t i = 0; i < got; ++i) read.push_back(static_cast<uint8_t>(piece[i]));
  EXPECT_EQ(read, kMembers[0].bytes);
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { zip.open("poses.npy", 99999); }),
                  {"a.npz", "poses.npy", "100000", "99999"});
}

// A directory that understates a deflated member's size (a bomb declaring
// little): reads stop at the stated size, and the rest is found and refused.
TEST_F(ZipArchiveTest, MemberLongerThanItsStatedSize) {
  write_zip(dir_ / "a.npz", {kMembers[0]});
  Bytes bad = file_bytes(dir_ / "a.npz");
  const size_t central = find_signature(bad, "PK\x01\x02");
  ASSERT_NE(central, std::string::npos);
  for (const size_t at : {size_t{22}, central + 24})  // the uncompressed size in the local and central headers
    for (int k = 0; k < 4; ++k) bad[at + k] = k == 0 ? 0x88 : k == 1 ? 0x13 : 0;  // 5000
  write_bytes(dir_ / "bad.npz", bad);
  const kpe::ZipArchive zip(dir_ / "bad.npz");
  EXPECT_EQ(zip.member_size("poses.npy"), 5000u);
  const std::string message = kpe_test::message_of<kpe::InputError>([&] { zip.read("poses.npy", 1 << 20); });
  expect_mentions(message, {"bad.npz", "poses.npy", "more data than its stated size"});
}

// NumPy's own .npz writers: the member list, each member byte for byte
// against np.save of the same array, and the values through the test .npy
// reader.
TEST_F(ZipArchiveTest, NumpySavez) {
  if (!kpe_test::has_numpy_python()) GTEST_SKIP() << "no /usr/bin/python3 with NumPy";
  const std::string script =
      "import numpy as np, sys\n"
      "d = sys.argv[1]\n"
      "poses = (np.arange(2 * 156, dtype=np.float32) * 0.25).reshape(2, 156)\n"
      "trans = np.array([[0, 0, 1], [0.5, -1, 2]], dtype=np.float32)\n"
      "np.savez(d + '/plain.npz', poses=poses, trans=trans)\n"
      "np.savez_compressed(d + '/compressed.npz', poses=poses, trans=trans)\n"
      "np.save(d + '/poses.npy', poses)\n"
      "np.save(d + '/trans.npy', trans)\n";
  kpe_test::run_numpy_script(dir_, script, dir_.string());
  for (const char* file : {"plain.npz", "compressed.npz"}) {
    SCOPED_TRACE(file);
    const kpe::ZipArchive zip(dir_ / file);
    EXPECT_EQ(zip.member_names(), (std::vector<std::string>{"poses.npy", "trans.npy"}));
    for (const char* member : {"poses.npy", "trans.npy"}) {
      const Bytes bytes = zip.read(member, 1 << 20);
      EXPECT_EQ(bytes, file_bytes(dir_ / member)) << member;
      // The member's bytes parse as .npy in memory, as an .npz importer reads them.
      kpe::MemoryByteReader in(std::as_bytes(std::span(bytes)), std::string(file) + ":" + member);
      const kpe::NpyArray<float> array = kpe::read_npy<float>(in);
      if (std::string(member) == "poses.npy") {
        EXPECT_EQ(array.shape, (std::vector<int64_t>{2, 156}));
        for (size_t i = 0; i < array.data.size(); ++i) EXPECT_EQ(array.data[i], 0.25f * i) << i;
      } else {
        EXPECT_EQ(array.shape, (std::vector<int64_t>{2, 3}));
        EXPECT_EQ(array.data, (std::vector<float>{0, 0, 1, 0.5f, -1, 2}));
      }
    }
  }
}

}  // namespace
