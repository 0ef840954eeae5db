// What the metadata probe found, handed to the reads of the file opened
// right after it (hdf5_inventory.h): its links and objects as the file
// holds them, and its variable-length strings, which those reads take and
// give exactly as a contained child of their own gives (multi-byte UTF-8,
// empty strings, the same refusal of invalid UTF-8) without forking one;
// any other read (without the inventory, of another open, of a shared open,
// of a file changed since the probe, a partial read, a value read twice)
// still has its own child.
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "host/hdf5/contained_call.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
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
std::vector<std::string> read_every_string(hid_t file, const std::string& path, kpe::Hdf5Inventory* inventory) {
  std::vector<std::string> all = kpe::read_string_dataset(file, "names", path, inventory);
  for (const std::string& s : kpe::read_string_dataset(file, "import_errors/reasons", path, inventory))
    all.push_back(s);
  for (const char* fixed : {"fixed_null", "fixed_space"})
    for (const std::string& s : kpe::read_string_dataset(file, fixed, path, inventory)) all.push_back(s);
  for (const char* attribute : {"skeleton", "empty", "ascii"})
    all.push_back(kpe::read_string_attribute(file, attribute, path, inventory));
  const kpe::H5Handle errors(H5Gopen2(file, "import_errors", H5P_DEFAULT));
  all.push_back(kpe::read_string_attribute(errors.get(), "title", path, inventory));
  const kpe::H5Handle names(H5Dopen2(file, "names", H5P_DEFAULT));
  all.push_back(kpe::read_string_attribute(names.get(), "units", path, inventory));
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

class Hdf5Inventory : public ::testing::Test {
 protected:
  TempDir dir;
  std::string path = dir.file("strings.h5");
  void SetUp() override { write_strings_file(path); }
};

TEST_F(Hdf5Inventory, ReadsAfterTheProbeNeedNoChildAndGiveWhatChildrenGive) {
  kpe::Hdf5Lock lock;
  std::vector<std::string> kept;
  {
    kpe::Hdf5Input input = kpe::open_hdf5_file(path);
    const uint64_t calls = kpe::contained_calls_started();
    kept = read_every_string(input.file.get(), path, &input.inventory);
    EXPECT_EQ(kpe::contained_calls_started(), calls);
    EXPECT_TRUE(input.inventory.strings.empty());  // each taken out as it was read
  }
  EXPECT_EQ(kept, written_strings());
  // The same open without its inventory: a child per variable-length item.
  kpe::Hdf5Input input = kpe::open_hdf5_file(path);
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(read_every_string(input.file.get(), path, nullptr), kept);
  EXPECT_EQ(kpe::contained_calls_started() - calls, kVariableItems);
}

// The strings kept are those of one open: another open of the same file,
// read-only or read-write, reads in children (the objects have the same
// addresses there).
TEST_F(Hdf5Inventory, AnotherOpenOfTheFileReadsInChildren) {
  kpe::Hdf5Lock lock;
  kpe::Hdf5Inventory inventory = kpe::open_hdf5_file(path).inventory;  // its file closed at once, nothing read
  ASSERT_EQ(inventory.strings.size(), kVariableItems);
  for (const unsigned mode : {H5F_ACC_RDONLY, H5F_ACC_RDWR}) {
    const kpe::H5Handle file(H5Fopen(path.c_str(), mode, H5P_DEFAULT));
    const uint64_t calls = kpe::contained_calls_started();
    EXPECT_EQ(read_every_string(file.get(), path, &inventory), written_strings());
    EXPECT_EQ(kpe::contained_calls_started() - calls, kVariableItems) << "mode " << mode;
  }
}

// A second open while the first is still open shares the first one's state
// inside libhdf5: nothing is kept for it. The first open's inventory, bound
// while it was alone, still serves it.
TEST_F(Hdf5Inventory, AFileOpenTwiceReadsInChildren) {
  kpe::Hdf5Lock lock;
  kpe::Hdf5Input first = kpe::open_hdf5_file(path);
  kpe::Hdf5Input second = kpe::open_hdf5_file(path);
  EXPECT_TRUE(second.inventory.strings.empty());
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(kpe::read_string_dataset(second.file.get(), "names", path, &second.inventory), kNames);
  EXPECT_EQ(kpe::contained_calls_started() - calls, 1u);
  EXPECT_EQ(kpe::read_string_dataset(first.file.get(), "names", path, &first.inventory), kNames);
  EXPECT_EQ(kpe::contained_calls_started() - calls, 1u);
}

TEST_F(Hdf5Inventory, AValueIsHandedOverOnceAndAPartialReadHasItsChild) {
  kpe::Hdf5Lock lock;
  kpe::Hdf5Input input = kpe::open_hdf5_file(path);
  const hid_t file = input.file.get();
  kpe::Hdf5Inventory* inventory = &input.inventory;
  const uint64_t calls = kpe::contained_calls_started();
  EXPECT_EQ(kpe::read_string_dataset(file, "names", path, inventory), kNames);
  EXPECT_EQ(kpe::contained_calls_started(), calls);
  EXPECT_EQ(kpe::read_string_dataset(file, "names", path, inventory), kNames);
  EXPECT_EQ(kpe::contained_calls_started(), calls + 1);
  EXPECT_EQ(kpe::read_string_dataset_head(file, "import_errors/reasons", 1, path),
            std::vector<std::string>{kErrors[0]});
  EXPECT_EQ(kpe::contained_calls_started(), calls + 2);
  expect_mentions(error_of([&] { kpe::read_string_dataset_head(file, "names", 7, path); }),
                  {path + ": dataset '/names' holds 6 values, fewer than 7"});
}

// The file rewritten after the probe (a string's bytes changed in place, the
// size the same): the read sees the new bytes, as a child reading the file
// would.
TEST_F(Hdf5Inventory, AFileChangedSinceTheProbeIsReadAgain) {
  // Its times an hour back, so that the rewrite changes them whatever the
  // clock's granularity.
  const timespec hour_ago[2] = {{time(nullptr) - 3600, 0}, {time(nullptr) - 3600, 0}};
  ASSERT_EQ(utimensat(AT_FDCWD, path.c_str(), hour_ago, 0), 0);
  kpe::Hdf5Lock lock;
  kpe::Hdf5Input input = kpe::open_hdf5_file(path);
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
  EXPECT_EQ(kpe::read_string_dataset(input.file.get(), "names", path, &input.inventory), now);
  EXPECT_EQ(kpe::contained_calls_started(), calls + 1);
  // Nothing more is given from what the probe read.
  EXPECT_TRUE(input.inventory.strings.empty());
  EXPECT_EQ(kpe::read_string_attribute(input.file.get(), "skeleton", path, &input.inventory), "kp17");
  EXPECT_EQ(kpe::contained_calls_started(), calls + 2);
}

// Text that is not UTF-8 is refused with the same message either way.
TEST_F(Hdf5Inventory, InvalidUtf8IsRefusedAsByAChild) {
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
    kpe::Hdf5Input input = kpe::open_hdf5_file(bad);
    const hid_t file = input.file.get();
    const uint64_t calls = kpe::contained_calls_started();
    EXPECT_EQ(error_of([&] { kpe::read_string_dataset(file, "names", bad, &input.inventory); }), names_error);
    EXPECT_EQ(error_of([&] { kpe::read_string_attribute(file, "skeleton", bad, &input.inventory); }), skeleton_error);
    EXPECT_EQ(kpe::contained_calls_started(), calls);
  }
  const kpe::H5Handle file(H5Fopen(bad.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  EXPECT_EQ(error_of([&] { kpe::read_string_dataset(file.get(), "names", bad, nullptr); }), names_error);
  EXPECT_EQ(error_of([&] { kpe::read_string_attribute(file.get(), "skeleton", bad, nullptr); }), skeleton_error);
}

// The probe keeps at most an eighth of its memory limit of strings: under a
// 16 MiB limit, the 3 MiB of /big are left to a child of their own.
TEST(Hdf5InventoryBudget, WhatPassesAnEighthOfTheMemoryLimitIsNotKept) {
  TempDir dir;
  const std::string path = dir.file("big.h5");
  const std::vector<std::string> big(3 << 10, std::string(1000, 'b')), small = {"s", "t"};
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file = kpe::create_hdf5_file(path, path);
    kpe::write_string_dataset(file.get(), "big", big, path);
    kpe::write_string_dataset(file.get(), "small", small, path);
  }
  const auto kept_sizes = [](const kpe::Hdf5Inventory& probed) {
    std::vector<size_t> sizes;
    for (const auto& [item, strings] : probed.strings) sizes.push_back(strings.size());
    std::sort(sizes.begin(), sizes.end());
    return sizes;
  };
  kpe::Hdf5Lock lock;
  EXPECT_EQ(kept_sizes(kpe::probe_hdf5_metadata(path)), (std::vector<size_t>{small.size(), big.size()}));
  const kpe::Hdf5Inventory probed = kpe::probe_hdf5_metadata(path, {.extra_bytes = 16 << 20});
  ASSERT_EQ(kept_sizes(probed), std::vector<size_t>{small.size()});
  EXPECT_EQ(probed.strings.begin()->second, small);
  // Without strings kept, the links and objects are listed all the same.
  const kpe::Hdf5Inventory none = kpe::probe_hdf5_metadata(path, {}, /*keep_strings=*/false);
  EXPECT_TRUE(none.strings.empty());
  EXPECT_EQ(none.objects.size(), 3u);
}

// The links and objects as written: a root, a group, a soft link to a
// chunked dataset of 10 rows in chunks of 4 (3 chunks, one partial) of
// which rows 0-7 are written (2 chunks stored), a contiguous and a compact
// dataset.
TEST(Hdf5InventoryListing, LinksLayoutsAndChunksAreThoseWritten) {
  TempDir dir;
  const std::string path = dir.file("listing.h5");
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file = kpe::create_hdf5_file(path, path);
    const kpe::H5Handle group(H5Gcreate2(file.get(), "g", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const hsize_t rows = 10, chunk = 4, written = 8;
    const kpe::H5Handle space(H5Screate_simple(1, &rows, nullptr));
    const kpe::H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    const kpe::H5Handle chunked(
        H5Dcreate2(group.get(), "chunked", H5T_NATIVE_INT, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    const std::vector<int> values(written, 7);
    const kpe::H5Handle memory(H5Screate_simple(1, &written, nullptr));
    const hsize_t first = 0;
    const kpe::H5Handle selected(H5Scopy(space.get()));
    H5Sselect_hyperslab(selected.get(), H5S_SELECT_SET, &first, nullptr, &written, nullptr);
    ASSERT_GE(H5Dwrite(chunked.get(), H5T_NATIVE_INT, memory.get(), selected.get(), H5P_DEFAULT, values.data()), 0);
    const std::vector<double> numbers = {1, 2, 3};
    kpe::write_vector_dataset(file.get(), "contiguous", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, numbers.data(), 3, path);
    const kpe::H5Handle compact_dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_layout(compact_dcpl.get(), H5D_COMPACT);
    const hsize_t two = 2;
    const kpe::H5Handle two_space(H5Screate_simple(1, &two, nullptr));
    const kpe::H5Handle compact(H5Dcreate2(file.get(), "compact", H5T_NATIVE_INT, two_space.get(), H5P_DEFAULT,
                                           compact_dcpl.get(), H5P_DEFAULT));
    ASSERT_TRUE(compact.valid());
    ASSERT_GE(H5Lcreate_soft("/g/chunked", file.get(), "alias", H5P_DEFAULT, H5P_DEFAULT), 0);
  }
  kpe::Hdf5Lock lock;
  const kpe::Hdf5Inventory inventory = kpe::probe_hdf5_metadata(path);
  std::vector<std::pair<std::string, H5L_type_t>> links;
  for (const kpe::InventoryLink& link : inventory.links) links.emplace_back(link.name, link.type);
  EXPECT_EQ(links, (std::vector<std::pair<std::string, H5L_type_t>>{{"alias", H5L_TYPE_SOFT},
                                                                     {"compact", H5L_TYPE_HARD},
                                                                     {"contiguous", H5L_TYPE_HARD},
                                                                     {"g", H5L_TYPE_HARD},
                                                                     {"g/chunked", H5L_TYPE_HARD}}));
  std::vector<std::tuple<std::string, H5O_type_t, H5D_layout_t, uint64_t>> objects;
  for (const kpe::InventoryObject& o : inventory.objects) objects.emplace_back(o.name, o.type, o.layout, o.chunks);
  EXPECT_EQ(objects, (std::vector<std::tuple<std::string, H5O_type_t, H5D_layout_t, uint64_t>>{
                         {"", H5O_TYPE_GROUP, H5D_LAYOUT_ERROR, 0},
                         {"compact", H5O_TYPE_DATASET, H5D_COMPACT, 0},
                         {"contiguous", H5O_TYPE_DATASET, H5D_CONTIGUOUS, 0},
                         {"g", H5O_TYPE_GROUP, H5D_LAYOUT_ERROR, 0},
                         {"g/chunked", H5O_TYPE_DATASET, H5D_CHUNKED, 2}}));
  std::set<haddr_t> addresses;
  for (const kpe::InventoryObject& o : inventory.objects) addresses.insert(o.address);
  EXPECT_EQ(addresses.size(), inventory.objects.size());
  EXPECT_TRUE(inventory.strings.empty());  // no strings in this file
}

}  // namespace
