// Untrusted HDF5 inputs: what is not a regular file is refused before the
// library sees it, and the metadata probe (a child process under memory and
// time limits) turns a child that overruns into "damaged HDF5 file".
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "host/hdf5/contained_call.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/metadata_probe.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using namespace kpe_test;

class UntrustedHdf5 : public ::testing::Test {
 protected:
  TempDir dir;
  std::string path = dir.file("in.h5");
};

// A FIFO would block H5Fis_hdf5 forever (the test's ctest timeout catches
// a regression).
TEST_F(UntrustedHdf5, FifoIsRefusedWithoutBlocking) {
  const std::string fifo = dir.file("fifo.h5");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_mentions(error_of([&] { kpe::CorpusReader::open(fifo); }), {fifo, "not a regular file (a FIFO)"});
  expect_mentions(error_of([&] { kpe::KpReader::open(fifo); }), {fifo, "not a regular file (a FIFO)"});
}

TEST_F(UntrustedHdf5, CharacterDeviceAndFolderAreRefused) {
  expect_mentions(error_of([&] { kpe::CorpusReader::open("/dev/zero"); }),
                  {"/dev/zero", "not a regular file (a character device)"});
  const std::string folder = dir.path().string();
  expect_mentions(error_of([&] { kpe::CorpusReader::open(folder); }), {folder, "is a folder"});
  expect_mentions(error_of([&] { kpe::CorpusReader::open(dir.file("none.h5")); }), {"none.h5: no such file"});
}

// A symbolic link to a regular file is that file.
TEST_F(UntrustedHdf5, SymlinkToACorpusOpens) {
  kpe::write_corpus(path, kp17_corpus({3, 4}), false);
  fs::create_symlink(path, dir.file("link.h5"));
  EXPECT_EQ(kpe::CorpusReader::open(dir.file("link.h5")).sequences(), 2);
}

// The probe of a sound corpus returns the strings it holds, as written: the
// /names dataset's two names and the skeleton attribute; without
// keep_strings, none.
TEST_F(UntrustedHdf5, ProbeOfASoundFilePasses) {
  kpe::write_corpus(path, kp17_corpus({3, 4}), false);
  kpe::Hdf5Lock lock;
  const auto strings = kpe::probe_hdf5_metadata(path).strings;
  const std::vector<std::string> names{"sequence 0", "sequence 1"};
  int names_seen = 0, skeletons_seen = 0;
  for (const auto& [item, values] : strings) {
    names_seen += !item.attribute && values == names;
    skeletons_seen += item.attribute && values == std::vector<std::string>{"kp17"};
  }
  EXPECT_EQ(names_seen, 1) << strings.size() << " items probed";
  EXPECT_EQ(skeletons_seen, 1) << strings.size() << " items probed";
  EXPECT_TRUE(kpe::probe_hdf5_metadata(path, {}, false).strings.empty());
}

// A real crash: a /names string whose global-heap object index is out of
// range makes libhdf5 1.10 read far outside its heap collection and
// segfault (h5py's f['names'][:] dies the same way); kpe, which follows
// such references only in contained children, refuses the file. Found by
// tools/fuzz_inputs.py as a one-byte flip; here the index is found by
// structure: each variable-length string is stored as (length u32, heap
// collection address u64, object index u32), the collection starting with
// "GCOL".
TEST_F(UntrustedHdf5, HeapIndexThatCrashesLibhdf5MeansDamaged) {
  kpe::CorpusData data = kp17_corpus({3, 4});
  data.names = {"walk", "jump"};
  kpe::write_corpus(path, data, false);
  std::string bytes = read_file_bytes(path);
  const uint64_t collection = bytes.find("GCOL");
  ASSERT_NE(collection, std::string::npos);
  const uint32_t length = 4;
  char reference[12];
  std::memcpy(reference, &length, 4);
  std::memcpy(reference + 4, &collection, 8);
  const size_t entry = bytes.find(std::string(reference, 12));
  ASSERT_NE(entry, std::string::npos);
  const uint32_t index = 0x7fffffff;
  std::memcpy(bytes.data() + entry + 12, &index, 4);
  write_text_file(path, bytes);
  // In the probe's child, or in the one that reads /names when the probe
  // kept nothing for it: which child reads garbage and which one faults
  // depends on memory layout.
  const std::string crashed = path + ": damaged HDF5 file (the HDF5 library crashed reading";
  expect_mentions(error_of([&] { kpe::CorpusReader::open(path); }), {crashed});
  expect_mentions(error_of([&] { kpe::describe_h5(path); }), {crashed});
}

// kpe would follow the link into a file the probe never saw.
TEST_F(UntrustedHdf5, ExternalLinkIsRefused) {
  kpe::write_corpus(path, kp17_corpus({3, 4}), false);
  kpe::write_corpus(dir.file("other.h5"), kp17_corpus({5}), false);
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_GE(H5Lcreate_external(dir.file("other.h5").c_str(), "/joints", file.get(), "extra", H5P_DEFAULT,
                                 H5P_DEFAULT), 0);
  }
  expect_mentions(error_of([&] { kpe::CorpusReader::open(path); }),
                  {path + ": link '/extra' points into another file"});
}

// The parent kills a child that runs past its time and calls the file
// damaged (a microsecond: no child opens a file that fast).
TEST_F(UntrustedHdf5, ProbeThatRunsOverTimeMeansDamaged) {
  kpe::write_corpus(path, kp17_corpus({3, 4}), false);
  kpe::Hdf5Lock lock;
  expect_mentions(error_of([&] { kpe::probe_hdf5_metadata(path, {.seconds = 1e-6}); }),
                  {path + ": damaged HDF5 file (reading its metadata took over 1e-06 s)"});
}

// A string dataset of 1M fixed 64-byte entries, never written (so stored as
// nothing but its fill value): reading it whole needs 64 MiB, which the
// probe allows by default and refuses under a 16 MiB limit, as it refuses
// the runaway allocations of damaged heaps.
TEST_F(UntrustedHdf5, ProbeThatRunsOutOfMemoryMeansDamaged) {
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    const kpe::H5Handle type(H5Tcopy(H5T_C_S1));
    H5Tset_size(type.get(), 64);
    const hsize_t count = 1 << 20, chunk = 1 << 16;
    const kpe::H5Handle space(H5Screate_simple(1, &count, nullptr));
    const kpe::H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    H5Pset_deflate(dcpl.get(), 1);
    const kpe::H5Handle names(
        H5Dcreate2(file.get(), "names", type.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    ASSERT_TRUE(names.valid());
  }
  EXPECT_LT(fs::file_size(path), 64u << 10);
  kpe::Hdf5Lock lock;
  kpe::probe_hdf5_metadata(path);
  expect_mentions(error_of([&] { kpe::probe_hdf5_metadata(path, {.extra_bytes = 16 << 20}); }),
                  {path + ": damaged HDF5 file (reading its metadata needed over 16 MiB)"});
}

// The containment itself, with bodies that behave as damaged files make
// libhdf5 behave.
TEST(ContainedCall, ReturnsWhatTheChildSendsEvenMegabytes) {
  kpe::Hdf5Lock lock;
  EXPECT_EQ(kpe::run_contained("f.h5", "x", {}, [](int fd) { kpe::send_to_parent(fd, "abc", 3); }), "abc");
  const std::string big(3 << 20, 'n');  // far beyond a pipe's buffer
  EXPECT_EQ(kpe::run_contained("f.h5", "x", {}, [&](int fd) { kpe::send_to_parent(fd, big.data(), big.size()); }),
            big);
}

TEST(ContainedCall, ChildThatCrashesLoopsOrRefusesIsReported) {
  kpe::Hdf5Lock lock;
  expect_mentions(error_of([] { kpe::run_contained("f.h5", "dataset '/x'", {}, [](int) { raise(SIGSEGV); }); }),
                  {"f.h5: damaged HDF5 file (the HDF5 library crashed reading dataset '/x': Segmentation fault)"});
  expect_mentions(error_of([] {
                    kpe::run_contained("f.h5", "dataset '/x'", {.seconds = 0.2}, [](int) {
                      volatile int spins = 0;
                      for (;;) spins = spins + 1;
                    });
                  }),
                  {"f.h5: damaged HDF5 file (reading dataset '/x' took over 0.2 s)"});
  expect_mentions(error_of([] {
                    kpe::run_contained("f.h5", "x", {}, [](int fd) {
                      kpe::end_contained(fd, kpe::ContainedExit::refused, "dataset '/x' is odd");
                    });
                  }),
                  {"f.h5: dataset '/x' is odd"});
}

// glibc prints "munmap_chunk(): invalid pointer" as it aborts on an
// allocator a damaged heap corrupted: not on kpe's stderr.
TEST(ContainedCall, WhatAChildPrintsAsItDiesStaysOutOfStderr) {
  kpe::Hdf5Lock lock;
  testing::internal::CaptureStderr();
  const std::string error = error_of([] {
    kpe::run_contained("f.h5", "x", {}, [](int) {
      const char noise[] = "munmap_chunk(): invalid pointer\n";
      ssize_t written = ::write(STDERR_FILENO, noise, sizeof noise - 1);
      (void)written;
      abort();
    });
  });
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(error, "f.h5: damaged HDF5 file (the HDF5 library crashed reading x: Aborted)");
}

}  // namespace
