// KpWriter throughput in each compression mode: the KP classes (and
// indicators) the CPU extractor gives for the engine's synthetic walkers,
// appended cyclically in batches of 3,000 frames (not a multiple of the
// chunk size), timed through commit(). Each file is read back with KpReader
// and compared with what was appended before its figures are printed.
// Usage: bench_kp_writer [folder] [frames] [indicator_frames] [threads]
// (defaults: /tmp, 1000000, 200000, 2); indicator_frames 0 skips the runs
// that also write /indicators.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/kp/extract_cpu.h"
#include "engine/motion/synthetic_motion.h"
#include "bench/bench_check.h"
#include "host/hdf5/kp_file.h"

namespace {

constexpr int kWidth = kpe::kNumPhrases;
constexpr int64_t kBatchFrames = 3000;

// Extracted once before the timed runs.
struct Pattern {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  int64_t frames = 0;
};

Pattern extracted_pattern() {
  const kpe::MotionBatch corpus = kpe::synthetic_corpus({400, 30, 300, 7});
  Pattern p;
  p.frames = corpus.frames();
  p.kp.resize(static_cast<size_t>(p.frames) * kWidth);
  p.indicators.resize(p.kp.size());
  kpe::ThreadPool pool(0);
  kpe::CpuExtractor cpu({kpe::Profile::paper, kpe::default_threshold(kpe::Profile::paper), {}}, pool);
  cpu.extract(kpe::view_of(corpus), {p.kp.data(), p.indicators.data()});
  return p;
}

// CPU seconds of all threads of the process: the machine is shared, so
// frames per CPU second tells the cost apart from the wait for a core.
constexpr const char* kBench = "bench_kp_writer";

// Row of the pattern that file row `row` holds: batch k starts at file row
// k * kBatchFrames and copies the pattern from (k * kBatchFrames) %
// (pattern.frames - kBatchFrames).
int64_t pattern_row(int64_t row, const Pattern& pattern) {
  const int64_t batch_start = row / kBatchFrames * kBatchFrames;
  return batch_start % (pattern.frames - kBatchFrames) + row - batch_start;
}

// Offsets and names of `frames` rows appended in batches of kBatchFrames,
// each batch two sequences "a" and "b" split at its middle.
std::vector<int64_t> expected_offsets(int64_t frames) {
  std::vector<int64_t> offsets = {0};
  for (int64_t done = 0; done < frames; done += kBatchFrames) {
    const int64_t n = std::min(kBatchFrames, frames - done);
    offsets.push_back(done + n / 2);
    offsets.push_back(done + n);
  }
  return offsets;
}

void check_read_back(const std::string& path, kpe::KpCompression compression, int64_t frames,
                     const Pattern& pattern, bool with_indicators) {
  const std::string what = path + " (" + std::string(kpe::kp_compression_id(compression)) + ")";
  const kpe::KpReader reader = kpe::KpReader::open(path);
  if (reader.frames() != frames)
    kpe_bench::fail_check(kBench, what + ": " + std::to_string(reader.frames()) + " rows, expected " +
                                      std::to_string(frames));
  if (reader.header().compression != compression)
    kpe_bench::fail_check(kBench, what + ": /kp stored as " +
                                      std::string(kpe::kp_compression_id(reader.header().compression)));
  if (reader.header().with_indicators != with_indicators)
    kpe_bench::fail_check(kBench, what + ": /indicators " + (with_indicators ? "missing" : "present"));
  if (reader.offsets() != expected_offsets(frames))
    kpe_bench::fail_check(kBench, what + ": /offsets differ from the appended batches");
  for (int64_t n = 0; n < reader.sequences(); ++n)
    if (reader.names()[n] != (n % 2 ? "b" : "a"))
      kpe_bench::fail_check(kBench, what + ": /names[" + std::to_string(n) + "] is " + reader.names()[n]);
  // Batch by batch: each is one contiguous run of the pattern.
  const kpe::Catalog& catalog = kpe::Catalog::get(kpe::Profile::paper);
  for (int64_t first = 0; first < frames; first += kBatchFrames) {
    const int64_t n = std::min(kBatchFrames, frames - first);
    const int64_t at = pattern_row(first, pattern) * kWidth;
    const std::vector<int8_t> kp = reader.read_kp(first, n);
    const std::string diff = kpe_bench::first_class_difference(catalog, pattern.kp.data() + at, kp.data(), n, first);
    if (!diff.empty()) kpe_bench::fail_check(kBench, what + ": /kp " + diff);
    if (!with_indicators) continue;
    const std::vector<float> indicators = reader.read_indicators(first, n);
    for (int64_t k = 0; k < n * kWidth; ++k)
      if (indicators[k] != pattern.indicators[at + k])
        kpe_bench::fail_check(kBench, what + ": /indicators row " + std::to_string(first + k / kWidth) + " (" +
                                          catalog[k % kWidth].id() + ") differs from what was appended");
  }
}

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

kpe::KpFileHeader header(kpe::KpCompression compression, bool with_indicators) {
  kpe::KpFileHeader h;
  for (const kpe::Phrase& p : kpe::Catalog::get(kpe::Profile::paper).phrases()) h.phrases.push_back(p.id());
  h.available.assign(kWidth, 1);
  h.profile = "paper";
  h.device = "bench";
  h.engine_version = "bench";
  h.skeleton = "smpl";
  h.source = "synthetic";
  h.compression = compression;
  h.with_indicators = with_indicators;
  return h;
}

void run(const std::string& path, kpe::KpCompression compression, int64_t frames, int threads,
         const Pattern& pattern, bool with_indicators) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = cpu_seconds();
  kpe::ThreadPool pool(threads);
  kpe::KpWriter writer(path, header(compression, with_indicators), true, pool);
  const std::vector<std::string> names = {"a", "b"};
  for (int64_t done = 0; done < frames;) {
    const int64_t n = std::min(kBatchFrames, frames - done);
    const int64_t at = pattern_row(done, pattern) * kWidth;
    const std::vector<int64_t> offsets = {0, n / 2, n};
    writer.append(pattern.kp.data() + at, with_indicators ? pattern.indicators.data() + at : nullptr, n,
                  offsets, names);
    done += n;
  }
  writer.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = cpu_seconds() - cpu_start;
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  check_read_back(path, compression, frames, pattern, with_indicators);
  const double raw = static_cast<double>(frames) * kWidth * (with_indicators ? 5 : 1);
  std::printf("%-16s %-11s threads=%d frames=%7lld  %6.2f s  %6.3f M frames/s  cpu %6.2f s  %6.3f M frames/cpu-s"
              "  %7.1f MB (%5.1f%% of raw)\n",
              std::string(kpe::kp_compression_id(compression)).c_str(), with_indicators ? "+indicators" : "kp only",
              threads, static_cast<long long>(frames), seconds, frames / seconds / 1e6, cpu, frames / cpu / 1e6,
              bytes / 1e6, 100.0 * bytes / raw);
  std::filesystem::remove(path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::printf("usage: bench_kp_writer [folder (/tmp)] [frames (1000000)] [indicator_frames (200000)] [threads (2)]\n");
    return 0;
  }
  const std::string folder = argc > 1 ? argv[1] : "/tmp";
  const int64_t frames = argc > 2 ? std::atoll(argv[2]) : 1000000;
  const int64_t indicator_frames = argc > 3 ? std::atoll(argv[3]) : 200000;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 2;
  const std::string path = (std::filesystem::path(folder) / "bench_kp_writer.kp.h5").string();
  const Pattern pattern = extracted_pattern();
  const kpe::KpCompression modes[] = {kpe::KpCompression::none, kpe::KpCompression::scaleoffset,
                                      kpe::KpCompression::scaleoffset_gzip, kpe::KpCompression::gzip};
  try {
    for (kpe::KpCompression mode : modes) run(path, mode, frames, threads, pattern, false);
    if (indicator_frames > 0)
      for (kpe::KpCompression mode : modes) run(path, mode, indicator_frames, threads, pattern, true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_kp_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
