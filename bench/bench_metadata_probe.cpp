// What the metadata probe (the child process that reads an untrusted HDF5
// file's metadata before kpe parses it in-process) costs per file: the
// median wall time of probe_hdf5_metadata() and the CPU time of its child
// (user + system: what the probe costs on a shared machine, where the wall
// time waits for a core), and the median wall time of a whole
// CorpusReader::open (probe included) with the contained calls it makes, on
// corpora of a few and of many sequences. Each corpus is checked first: the
// reader must give back the names written.
// Usage: bench_metadata_probe [folder] [sequences,...] [repeats]
// (defaults: /tmp, 16,100000, 21).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "host/hdf5/contained_call.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/metadata_probe.h"

namespace {

constexpr const char* kBench = "bench_metadata_probe";

// A kp17 corpus of `sequences` sequences of 2 frames each, named "sequence N".
kpe::CorpusData corpus_of(int64_t sequences) {
  kpe::CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kpe::kNumJoints;
  for (int64_t n = 0; n < sequences; ++n) {
    data.offsets.push_back(data.offsets.back() + 2);
    data.names.push_back("sequence " + std::to_string(n));
  }
  data.joints.assign(static_cast<size_t>(data.offsets.back()) * kpe::kNumJoints * 3, 0.5f);
  return data;
}

// CPU milliseconds of the waited-for children of this process so far.
double children_cpu_ms() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  const auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec / 1e3; };
  return ms(usage.ru_utime) + ms(usage.ru_stime);
}

template <class F>
double median_ms(int repeats, F&& f) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string folder = argc > 1 ? argv[1] : "/tmp";
  std::vector<int64_t> sizes;
  std::stringstream list(argc > 2 ? argv[2] : "16,100000");
  for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stoll(item));
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 21;
  for (const int64_t sequences : sizes) {
    const std::string path = folder + "/bench_probe_" + std::to_string(sequences) + ".h5";
    const kpe::CorpusData data = corpus_of(sequences);
    kpe::write_corpus(path, data, true);
    if (kpe::CorpusReader::open(path).names() != data.names)
      kpe_bench::fail_check(kBench, path + ": the names read back differ from those written");
    const double cpu_before = children_cpu_ms();
    const double probe = median_ms(repeats, [&] {
      kpe::Hdf5Lock lock;
      kpe::probe_hdf5_metadata(path);
    });
    const double child_cpu = (children_cpu_ms() - cpu_before) / repeats;
    const uint64_t calls_before = kpe::contained_calls_started();
    const double open = median_ms(repeats, [&] { kpe::CorpusReader::open(path); });
    const double calls = static_cast<double>(kpe::contained_calls_started() - calls_before) / repeats;
    std::printf("%lld sequences (%.1f MiB): probe %.2f ms (child CPU %.2f ms), CorpusReader::open with the "
                "probe %.2f ms, %.0f contained call(s) (medians of %d)\n",
                static_cast<long long>(sequences), std::filesystem::file_size(path) / 1048576.0, probe, child_cpu,
                open, calls, repeats);
    std::filesystem::remove(path);
  }
  return 0;
}
