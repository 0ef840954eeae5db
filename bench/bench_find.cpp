// kpe find over a large KP file: the first query builds the run index
// (every frame read once), later queries read only their columns' runs.
// The KP is synthesised: per column, a class that changes with probability
// 1/16 a frame (runs of about 16 frames, the density of real motion's runs
// at threshold 1e-4 within a factor of two), in sequences of 300 frames.
// Before any figure, each timed query's matches from the index are checked
// against a scan of the input (--no-index), query by query.
// Usage: bench_find [--frames N] [--indicators] [--dir DIR] [--keep] [--checks K]
// (--checks K: only the first K queries are checked by a scan; the rest are
// timed without a check, and say so)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "engine/base/thread_pool.h"
#include "host/find/find_run.h"
#include "host/hdf5/kp_file.h"

namespace {

constexpr const char* kBench = "bench_find";
constexpr int64_t kSequenceFrames = 300;

struct Options {
  int64_t frames = 10'000'000;
  bool indicators = false;
  bool keep = false;
  size_t checks = SIZE_MAX;  // queries checked against a scan (each reads every frame)
  std::string dir = std::filesystem::temp_directory_path().string();
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU seconds of this process so far: on a shared machine the wall time
// says more about the neighbours.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// xorshift64*: the generator must keep up with writing 392 cells a frame.
struct Cheap {
  uint64_t s = 0x9e3779b97f4a7c15ull;
  uint64_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 2685821657736338717ull;
  }
};

void write_input(const std::string& path, const Options& o) {
  kpe::KpFileHeader h;
  for (const kpe::Phrase& p : kpe::Catalog::get(kpe::Profile::paper).phrases()) h.phrases.push_back(p.id());
  h.available.assign(h.phrases.size(), 1);
  h.profile = "paper";
  h.device = "synthetic";
  h.engine_version = "bench";
  h.skeleton = "kp17";
  h.source = "bench_find";
  h.with_indicators = o.indicators;
  h.total_frames = o.frames;
  kpe::ThreadPool pool(0);
  kpe::KpWriter writer(path, h, true, pool);
  Cheap rng;
  std::vector<int8_t> current(kpe::kNumPhrases, 0);
  std::vector<float> level(kpe::kNumPhrases, 0.0f);
  const int64_t batch = 100 * kSequenceFrames;
  std::vector<int8_t> kp;
  std::vector<float> ind;
  for (int64_t done = 0; done < o.frames;) {
    const int64_t frames = std::min(batch, o.frames - done);
    kp.resize(frames * kpe::kNumPhrases);
    if (o.indicators) ind.resize(kp.size());
    std::vector<int64_t> offsets{0};
    std::vector<std::string> names;
    for (int64_t f = 0; f < frames; ++f) {
      if (f % kSequenceFrames == 0) {
        names.push_back("synthetic_" + std::to_string((done + f) / kSequenceFrames));
        offsets.push_back(std::min(frames, f + kSequenceFrames));
      }
      for (int c = 0; c < kpe::kNumPhrases; ++c) {
        const uint64_t r = rng.next();
        if ((r & 15) == 0) {
          current[c] = static_cast<int8_t>(static_cast<int>((r >> 8) % 3) - 1);
          level[c] = 0.002f + 0.03f * static_cast<float>((r >> 16) & 1023) / 1024.0f;
        }
        kp[f * kpe::kNumPhrases + c] = current[c];
        if (o.indicators) ind[f * kpe::kNumPhrases + c] = current[c] * level[c];
      }
    }
    writer.append(kp.data(), o.indicators ? ind.data() : nullptr, frames, offsets, names);
    done += frames;
  }
  writer.commit();
}

std::string same_matches(const kpe::FindResult& a, const kpe::FindResult& b) {
  if (a.matches.size() != b.matches.size())
    return std::to_string(a.matches.size()) + " matches, the scan " + std::to_string(b.matches.size());
  for (size_t i = 0; i < a.matches.size(); ++i)
    if (a.matches[i].name != b.matches[i].name || a.matches[i].frames != b.matches[i].frames ||
        a.matches[i].amplitude != b.matches[i].amplitude)
      return "match " + std::to_string(i) + " differs from the scan's";
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) o.frames = std::atoll(argv[++i]);
    else if (a == "--indicators") o.indicators = true;
    else if (a == "--keep") o.keep = true;
    else if (a == "--checks" && i + 1 < argc) o.checks = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--dir" && i + 1 < argc) o.dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--indicators] [--dir DIR] [--keep] [--checks K]\n", kBench);
      return 2;
    }
  }
  const std::string path = (std::filesystem::path(o.dir) / "bench_find.h5").string();
  auto t0 = std::chrono::steady_clock::now();
  write_input(path, o);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("input: %lld frames (%s), %.2f GB, written in %.1f s\n", static_cast<long long>(o.frames),
              o.indicators ? "classes and indicators" : "classes", std::filesystem::file_size(path) / 1e9,
              seconds_since(t0));
  std::filesystem::remove(path + ".kpindex");
  const auto request = [&](const std::string& query, bool index) {
    kpe::FindRequest r;
    r.input.input = path;
    r.query = query;
    r.settings.criterion = o.indicators ? kpe::Criterion::amplitude : kpe::Criterion::sign;
    r.use_index = index;
    return r;
  };
  const std::vector<std::string> queries{
      "left wrist moves upwards",
      "left wrist moves upwards then downwards",
      "left leg bends twice",
      "left wrist moves upwards then right wrist moves upwards",
      "pp:left_wrist:ud+ & lap:left_leg- & gvp:fb+",
      "left wrist is above head. Simultaneously, right wrist is below head",
  };
  t0 = std::chrono::steady_clock::now();
  double cpu0 = cpu_seconds();
  const kpe::FindResult first = kpe::run_find(request(queries[0], true));
  const double build = seconds_since(t0), build_cpu = cpu_seconds() - cpu0;
  if (!first.index_built) kpe_bench::fail_check(kBench, "the first query did not build the index");
  std::printf("first query (builds the index): %.2f s (%.2f s CPU); index %.2f GB (%.0f bytes a frame) at %s\n", build,
              build_cpu, std::filesystem::file_size(first.index_path) / 1e9,
              std::filesystem::file_size(first.index_path) / static_cast<double>(o.frames), first.index_path.c_str());
  for (size_t k = 0; k < queries.size(); ++k) {
    const std::string& q = queries[k];
    t0 = std::chrono::steady_clock::now();
    cpu0 = cpu_seconds();
    const kpe::FindResult r = kpe::run_find(request(q, true));
    const double later = seconds_since(t0), later_cpu = cpu_seconds() - cpu0;
    if (r.index_built) kpe_bench::fail_check(kBench, "a later query rebuilt the index");
    std::string checked = "not checked";
    if (k < o.checks) {
      t0 = std::chrono::steady_clock::now();
      const kpe::FindResult scanned = kpe::run_find(request(q, false));
      if (const std::string d = same_matches(r, scanned); !d.empty()) kpe_bench::fail_check(kBench, "'" + q + "': " + d);
      char text[64];
      std::snprintf(text, sizeof text, "as a scan in %.1f s", seconds_since(t0));
      checked = text;
    }
    std::printf("later query %-70s %8zu matches  %.3f s (%.3f s CPU) from the index; %s\n", ("'" + q + "'").c_str(),
                r.matches.size(), later, later_cpu, checked.c_str());
  }
  if (!o.keep) {
    std::filesystem::remove(path);
    std::filesystem::remove(path + ".kpindex");
  }
  return 0;
}
