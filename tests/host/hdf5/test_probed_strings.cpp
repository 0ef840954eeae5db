// The variable-length strings the metadata probe read, kept for the reads
// of the file opened right after it: those reads give exactly what a
// contained child of their own gives (multi-byte UTF-8, empty strings, the
// same refusal of invalid UTF-8) without forking one, and any other read
// (another open, a read-write or shared open, a file changed since the
// probe, a partial read, a value read twice) still has its own child.
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "host/hdf5/contained_call.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/metadata_probe.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;

// Strings of every kind a kpe input holds.
const std::vector<std::string> kNames = {"walk", "café au lait", "日本語の説明", "", "🙂 wave", "x"};
const std::vector<std::string> kErrors = {"m006: a NaN at frame 1", ""};
const std::string kTitle = "Ωmega ünïcode", kUnits = "ü";

void write_fixed_dataset(hid_t loc, const char* name, size_t size, H5T_str_t pad, const std::string& chars) {
  const kpe::H5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), size);
  H5Tset_strpad(type.get(), pad);
  const hsize_t count = chars.size() / size;
  kpe::write_vector_dataset(loc, name, type.get(), type.get(), chars.data(), count, "test");
}

// A vlen ASCII attribute, as files written by C code carry.
void write_ascii_attribute(hid_t object, const char* name, const char* value) {
  const kpe::H5Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  const kpe::H5Handle space(H5Screate(H5S_SCALAR));
  const kpe::H5Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  ASSERT_GE(H5Awrite(attribute.get(), type.get(), &value), 0);
}

void write_strings_file(const std::string& path) {
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file = kpe::create_hdf5_file(path, path);
  const hid_t f = file.get();
  kpe::write_string_dataset(f, "names", kNames, path);
  const kpe::H5Handle errors(H5Gcreate2(f, "import_errors", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  kpe::write_string_dataset(errors.get(), "reasons", kErrors, path);
  write_fixed_dataset(f, "fixed_null", 8, H5T_STR_NULLPAD, std::string("abc\0\0\0\0\0defghijk", 16));
  write_fixed_dataset(f, "fixed_space", 4, H5T_STR_SPACEPAD, "ab  cdef");
  kpe::write_string_attribute(f, "skeleton", "kp17", path);
  kpe::write_string_attribute(f, "empty", "", path);
  write_ascii_attribute(f, "ascii", "plain text");
  kpe::write_string_attribute(errors.get(), "title", kTitle, path);
  const kpe::H5Handle names(H5Dopen2(f, "names", H5P_DEFAULT));
  kpe::write_string_attribute(names.get(), "units", kUnits, path);
}

// Every string of write_strings_file, read through kpe's readers, in one
// list; 7 of its items are variable-length.
constexpr uint64_t kVariableItems = 7;
std::vector<std::string> read_every_string(hid_t file, const std::string& path) {
  std::vector<std::string> all = kpe::read_string_dataset(file, "names", path);
  for (const std::string& s : kpe::read_string_dataset(file, "import_errors/reasons", path)) all.push_back(s);
  for (const char* fixed : {"fixed_null", "fixed_space"})
    for (const std::string& s : kpe::read_string_dataset(file, fixed, path)) all.push_back(s);
  for (const char* attribute : {"skeleton", "empty", "ascii"})
    all.push_back(kpe::read_string_attribute(file, attribute, path));
  const kpe::H5Handle errors(H5Gopen2(file, "import_errors", H5P_DEFAULT));
  all.push_back(kpe::read_string_attribute(errors.get(), "title", path));
  const kpe::H5Handle names(H5Dopen2(file, "names", H5P_DEFAULT));
  all.push_back(kpe::read_string_attribute(names.get(), "units", path));
  return all;
}

std::vector<std::string> written_strings() {
  std::vector<std::string> all = kNames;
  all.insert(all.end(), kErrors.begin(), kErrors.end());
  for (const char* s : {"abc", "defghijk", "ab", "cdef", "kp17", "", "plain text"}) all.push_back(s);
  all.push_back(kTitle);
  all.push_back(kUnits);
  return all;
}

class ProbedStrings : public ::testing::Test {
 protected:
  TempDir dir;
  std::string path = dir.file("strings.h5");
  void SetUp() override { write_strings_file(path); }
};

TEST_F(ProbedStrings, ReadsAfterTheProbeNeedNoChildAndGiveWhatChildrenGive) {
  kpe::Hdf5Lock lock;
  std::vector<std::string> kept;
  {
    const kpe::H5Handle file = kpe::open_hdf5_file(path);
    const uint64_t calls = kpe::contained_calls_started();
    kept = read_every_string(file.get(), path);
    EXPECT_EQ(kpe::contained_calls_started(), calls);
  }
  EXPECT_EQ(kept, written_strings());
  // An open without the probe: a child per variable-length item.
  const kpe::H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(read_every_string(file.get(), path), kept);
  EXPECT_EQ(kpe::contained_calls_started() - calls, kVariableItems);
}

// The strings kept are those of one open: another open of the same file,
// read-only or read-write, reads in children (the objects have the same
// addresses there).
TEST_F(ProbedStrings, AnotherOpenOfTheFileReadsInChildren) {
  kpe::Hdf5Lock lock;
  kpe::open_hdf5_file(path);  // closed at once, its strings kept unread
  for (const unsigned mode : {H5F_ACC_RDONLY, H5F_ACC_RDWR}) {
    const kpe::H5Handle file(H5Fopen(path.c_str(), mode, H5P_DEFAULT));
    const uint64_t calls = kpe::contained_calls_started();
    EXPECT_EQ(read_every_string(file.get(), path), written_strings());
    EXPECT_EQ(kpe::contained_calls_started() - calls, kVariableItems) << "mode " << mode;
  }
}

// A second open while the first is still open shares the first one's state
// inside libhdf5: nothing is kept for it.
TEST_F(ProbedStrings, AFileOpenTwiceReadsInChildren) {
  kpe::Hdf5Lock lock;
  const kpe::H5Handle first = kpe::open_hdf5_file(path);
  const kpe::H5Handle second = kpe::open_hdf5_file(path);
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(kpe::read_string_dataset(second.get(), "names", path), kNames);
  EXPECT_EQ(kpe::read_string_dataset(first.get(), "names", path), kNames);
  EXPECT_EQ(kpe::contained_calls_started() - calls, 2u);
}

TEST_F(ProbedStrings, AValueIsHandedOverOnceAndAPartialReadHasItsChild) {
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file = kpe::open_hdf5_file(path);
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(kpe::read_string_dataset(file.get(), "names", path), kNames);
  EXPECT_EQ(kpe::contained_calls_started(), calls);
  EXPECT_EQ(kpe::read_string_dataset(file.get(), "names", path), kNames);
  EXPECT_EQ(kpe::contained_calls_started(), calls + 1);
  EXPECT_EQ(kpe::read_string_dataset_head(file.get(), "import_errors/reasons", 1, path),
            std::vector<std::string>{kErrors[0]});
  EXPECT_EQ(kpe::contained_calls_started(), calls + 2);
  expect_mentions(error_of([&] { kpe::read_string_dataset_head(file.get(), "names", 7, path); }),
                  {path + ": dataset '/names' holds 6 values, fewer than 7"});
}

// The file rewritten after the probe (a string's bytes changed in place, the
// size the same): the read sees the new bytes, as a child reading the file
// would.
TEST_F(ProbedStrings, AFileChangedSinceTheProbeIsReadAgain) {
  // Its times an hour back, so that the rewrite changes them whatever the
  // clock's granularity.
  const timespec hour_ago[2] = {{time(nullptr) - 3600, 0}, {time(nullptr) - 3600, 0}};
  ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), hour_ago, 0), 0);
  kpe::Hdf5Lock lock;
  const kpe::H5Handle file = kpe::open_hdf5_file(path);
  const std::string bytes = read_file_bytes(path);
  const size_t at = bytes.find("walk");
  ASSERT_NE(at, std::string::npos);
  {
    std::fstream rewrite(path, std::ios::in | std::ios::out | std::ios::binary);
    rewrite.seekp(static_cast<std::streamoff>(at));
    rewrite.write("wxlk", 4);
  }
  std::vector<std::string> now = kNames;
  now[0] = "wxlk";
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(kpe::read_string_dataset(file.get(), "names", path), now);
  EXPECT_EQ(kpe::contained_calls_started(), calls + 1);
  // Nothing more is given from what the probe read.
  EXPECT_EQ(kpe::read_string_attribute(file.get(), "skeleton", path), "kp17");
  EXPECT_EQ(kpe::contained_calls_started(), calls + 2);
}

// Text that is not UTF-8 is refused with the same message either way.
TEST_F(ProbedStrings, InvalidUtf8IsRefusedAsByAChild) {
  const std::string bad = dir.file("bad.h5");
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file = kpe::create_hdf5_file(bad, bad);
    const std::vector<std::string> names = {"ok", "caf\xc3", "\xff\xfe"};
    kpe::write_string_dataset(file.get(), "names", names, bad);
    kpe::write_string_attribute(file.get(), "skeleton", "kp\x80", bad);
  }
  const std::string names_error = bad + ": dataset '/names' entry 1 is not valid UTF-8";
  const std::string skeleton_error = bad + ": attribute 'skeleton' is not valid UTF-8";
  kpe::Hdf5Lock lock;
  {
    const kpe::H5Handle file = kpe::open_hdf5_file(bad);
    const uint64_t calls = kpe::contained_calls_started();
    EXPECT_EQ(error_of([&] { kpe::read_string_dataset(file.get(), "names", bad); }), names_error);
    EXPECT_EQ(error_of([&] { kpe::read_string_attribute(file.get(), "skeleton", bad); }), skeleton_error);
    EXPECT_EQ(kpe::contained_calls_started(), calls);
  }
  const kpe::H5Handle file(H5Fopen(bad.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  EXPECT_EQ(error_of([&] { kpe::read_string_dataset(file.get(), "names", bad); }), names_error);
  EXPECT_EQ(error_of([&] { kpe::read_string_attribute(file.get(), "skeleton", bad); }), skeleton_error);
}

// The probe keeps at most an eighth of its memory limit of strings: under a
// 16 MiB limit, the 3 MiB of /big are left to a child of their own.
TEST(ProbedStringsBudget, WhatPassesAnEighthOfTheMemoryLimitIsNotKept) {
  TempDir dir;
  const std::string path = dir.file("big.h5");
  const std::vector<std::string> big(3 << 10, std::string(1000, 'b')), small = {"s", "t"};
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file = kpe::create_hdf5_file(path, path);
    kpe::write_string_dataset(file.get(), "big", big, path);
    kpe::write_string_dataset(file.get(), "small", small, path);
  }
  const auto kept_sizes = [](const kpe::ProbedStrings& probed) {
    std::vector<size_t> sizes;
    for (const auto& [item, strings] : probed) sizes.push_back(strings.size());
    std::sort(sizes.begin(), sizes.end());
    return sizes;
  };
  kpe::Hdf5Lock lock;
  EXPECT_EQ(kept_sizes(kpe::probe_hdf5_metadata(path)), (std::vector<size_t>{small.size(), big.size()}));
  const kpe::ProbedStrings probed = kpe::probe_hdf5_metadata(path, {.extra_bytes = 16 << 20});
  ASSERT_EQ(kept_sizes(probed), std::vector<size_t>{small.size()});
  EXPECT_EQ(probed.begin()->second, small);
}

}  // namespace
