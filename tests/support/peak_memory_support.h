// Peak-memory tests of `kpe` runs (KPE_BINARY, set by the test target) on
// one sequence of millions of frames that costs a few KB (a corpus) or MB
// (a KP file) on disk.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/motion/joints.h"
#include "host/hdf5/chunk_filters.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/kp_file.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe_test {

// The fixed overhead beyond --memory: the binary and its libraries, thread
// stacks and per-thread extraction buffers, HDF5's own caches, the writer's
// chunk buffers and the per-sequence tables. Measured at about 30 MB.
constexpr int64_t kFixedOverheadBytes = int64_t{64} << 20;

// A kp17 corpus of one sequence of `frames` frames that stores none of them:
// /joints is chunked and unwritten, so every coordinate reads as the fill
// value 0 (a still, degenerate pose: class 0 throughout). A few KB on disk.
// With `text`, the sequence has it as its /texts entry. With `names`, the
// frames are split evenly among that many sequences (then the names are most
// of the file).
inline void write_unwritten_corpus(const std::string& path, int64_t frames, const std::string& text = "",
                                   const std::vector<std::string>& names = {"long"}) {
  using namespace kpe;
  Hdf5Lock lock;
  const H5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const hsize_t dims[3] = {static_cast<hsize_t>(frames), kNumJoints, 3};
  const hsize_t chunk[3] = {4096, kNumJoints, 3};
  const H5Handle space(H5Screate_simple(3, dims, nullptr));
  const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), 3, chunk);
  const H5Handle joints(H5Dcreate2(file.get(), "joints", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(),
                                   H5P_DEFAULT));
  std::vector<int64_t> offsets(names.size() + 1);
  for (size_t n = 0; n < offsets.size(); ++n) offsets[n] = frames * static_cast<int64_t>(n) / static_cast<int64_t>(names.size());
  write_vector_dataset(file.get(), "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, offsets.data(), offsets.size(), path);
  write_string_dataset(file.get(), "names", names, path);
  if (!text.empty()) write_string_dataset(file.get(), "texts", std::vector<std::string>(names.size(), text), path);
  write_string_attribute(file.get(), "skeleton", "kp17", path);
  write_double_attribute(file.get(), "fps", 30.0, path);
}

// A KP file with indicators (kpe's layout, the header of kp_header) of one
// sequence "long" of `frames` frames, every class and indicator 0, that costs
// a few MB on disk: /kp and /indicators are deflated (as --compression gzip
// stores /kp) and every chunk is the same few bytes, stored as they are.
// Unlike unwritten chunks, which read as the fill value, these are read and
// inflated through the reader's chunk caches, as an extracted file's are.
// With `kp_chunk` ([kKpChunkFrames, P] classes), every /kp chunk holds it
// instead of zeros (a pattern that flickers makes millions of runs).
inline void write_constant_kp_file(const std::string& path, int64_t frames, const std::vector<int8_t>& kp_chunk = {}) {
  using namespace kpe;
  const KpFileHeader header = kp_header(KpCompression::gzip, true);
  const auto width = static_cast<hsize_t>(header.phrases.size());
  {
    KpWriter writer(path, header, false, test_pool());
    const std::vector<int8_t> kp(2 * width, 0);
    const std::vector<float> indicators(2 * width, 0.0f);
    const std::vector<int64_t> offsets{0, 2};
    const std::vector<std::string> names{"long"};
    writer.append(kp.data(), indicators.data(), 2, offsets, names);
    writer.commit();
  }
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  for (const char* name : {"kp", "indicators", "offsets"}) ASSERT_GE(H5Ldelete(file.get(), name, H5P_DEFAULT), 0);
  const auto write_constant = [&](const char* name, hid_t type, const std::vector<int8_t>& content) {
    const hsize_t dims[2] = {static_cast<hsize_t>(frames), width};
    const hsize_t chunk[2] = {static_cast<hsize_t>(kKpChunkFrames), width};
    const H5Handle space(H5Screate_simple(2, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 2, chunk);
    H5Pset_deflate(dcpl.get(), 1);
    const H5Handle dataset(H5Dcreate2(file.get(), name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    std::vector<uint8_t> raw(chunk[0] * chunk[1] * H5Tget_size(type), 0);
    if (!content.empty()) {
      ASSERT_EQ(content.size(), raw.size());
      std::copy(content.begin(), content.end(), raw.begin());
    }
    const std::vector<uint8_t> packed = zlib_compress(raw, 1);
    for (hsize_t row = 0; row < dims[0]; row += chunk[0]) {
      const hsize_t offset[2] = {row, 0};
      ASSERT_GE(H5Dwrite_chunk(dataset.get(), H5P_DEFAULT, 0, offset, packed.size(), packed.data()), 0);
    }
  };
  write_constant("kp", H5T_STD_I8LE, kp_chunk);
  write_constant("indicators", H5T_IEEE_F32LE, {});
  const std::vector<int64_t> offsets{0, frames};
  write_vector_dataset(file.get(), "offsets", H5T_STD_I64LE, H5T_NATIVE_INT64, offsets.data(), offsets.size(), path);
}

// A run of `kpe ARGS...` as a child: its exit status (-1 when a signal
// ended it), its stderr and its peak resident memory (bytes), its stdout
// discarded; under an address-space limit (RLIMIT_AS) of `address_space`
// bytes when > 0, so that a run that would allocate gigabytes fails instead
// of taking the machine's memory. fork, not vfork or posix_spawn: a child
// sharing this process's memory until exec would report this process's peak;
// a forked copy starts at this process's peak, which it resets to its
// current resident size (small next to kpe's) before exec.
struct MeasuredRun {
  int status = -1;
  std::string err;
  int64_t peak_rss = 0;
};

inline MeasuredRun measured_kpe_run(std::vector<std::string> args, int64_t address_space = 0) {
  args.insert(args.begin(), KPE_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int err_pipe[2];
  if (pipe(err_pipe) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(err_pipe[1], 2);
    close(err_pipe[0]);
    const int clear_refs = open("/proc/self/clear_refs", O_WRONLY);  // "5": reset the peak RSS
    if (clear_refs >= 0 && write(clear_refs, "5", 1) == 1) close(clear_refs);
    if (address_space > 0) {
      const rlimit limit{static_cast<rlim_t>(address_space), static_cast<rlim_t>(address_space)};
      setrlimit(RLIMIT_AS, &limit);
    }
    execv(KPE_BINARY, argv.data());
    _exit(127);
  }
  close(err_pipe[1]);
  MeasuredRun run;
  char buffer[4096];
  for (ssize_t n; (n = read(err_pipe[0], buffer, sizeof buffer)) > 0;) run.err.append(buffer, static_cast<size_t>(n));
  close(err_pipe[0]);
  int status = 0;
  rusage usage{};
  EXPECT_EQ(wait4(pid, &status, 0, &usage), pid);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.peak_rss = int64_t{usage.ru_maxrss} * 1024;
  return run;
}

// Peak resident memory (bytes) of `kpe ARGS...`, which must succeed.
inline int64_t peak_rss_of_kpe(std::vector<std::string> args) {
  const std::string command = args.empty() ? "" : args[0];
  const MeasuredRun run = measured_kpe_run(std::move(args));
  EXPECT_EQ(run.status, 0) << "kpe " << command << " failed: " << run.err;
  return run.peak_rss;
}

}  // namespace kpe_test
