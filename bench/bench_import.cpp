// `kpe import` throughput (files/s, source frames/s) on all cores: the
// Bandai-Namco BVH recordings in ../shared, and a folder of small HumanML3D
// joint .npy files the benchmark writes itself. Before timing, each import
// is checked: every file becomes one sequence with as many frames as the
// source holds (BVH frames counted from the files' `Frames:` lines), and the
// .npy joints come out at the positions their values give, in metres, z up.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "engine/base/thread_pool.h"
#include "host/hdf5/corpus_file.h"
#include "host/import/import_run.h"
#include "tests/host/import/import_fixtures.h"

namespace {

namespace fs = std::filesystem;
constexpr const char* kBench = "bench_import";
constexpr int64_t kNpyFrames = 60;

// Frames the BVH files say they hold, read from their text.
int64_t declared_bvh_frames(const fs::path& folder, int64_t& files) {
  int64_t frames = 0;
  files = 0;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().extension() != ".bvh") continue;
    std::ifstream in(e.path());
    for (std::string line; std::getline(in, line);)
      if (line.rfind("Frames:", 0) == 0) {
        frames += std::stoll(line.substr(7));
        ++files;
        break;
      }
  }
  return frames;
}

// Joint j of frame t of file k: (k / 1000 + t / 100, j / 20 + 1, t / 50), y up:
// a body to the plausibility checks (the head 0.75 m above the pelvis, a
// standing height of 1.25 m, 0.45 m/s), which every import runs.
float npy_value(int64_t k, int64_t t, int j, int c) {
  return c == 0 ? 0.001f * k + 0.01f * t : c == 1 ? 0.05f * j + 1.0f : 0.02f * t;
}

void write_npy_folder(const fs::path& folder, int64_t files) {
  fs::remove_all(folder);
  for (int64_t k = 0; k < files; ++k) {
    std::vector<float> v;
    for (int64_t t = 0; t < kNpyFrames; ++t)
      for (int j = 0; j < 22; ++j)
        for (int c = 0; c < 3; ++c) v.push_back(npy_value(k, t, j, c));
    char name[32];
    std::snprintf(name, sizeof name, "%06lld.npy", static_cast<long long>(k));
    kpe_test::write_file(folder / name, kpe_test::npy_bytes<float>({kNpyFrames, 22, 3}, v));
  }
}

// Frame 0 of every sequence in KP form: the pelvis (HumanML3D joint 0) at
// (x, -z, y) of its source values.
void check_npy_corpus(const std::string& path, int64_t files) {
  const kpe::CorpusReader reader = kpe::CorpusReader::open(path);
  if (reader.sequences() != files || reader.source_frames() != files * kNpyFrames)
    kpe_bench::fail_check(kBench, path + ": " + std::to_string(reader.sequences()) + " sequences, " +
                                      std::to_string(reader.source_frames()) + " frames, expected " +
                                      std::to_string(files) + " of " + std::to_string(kNpyFrames));
  kpe::ThreadPool pool(0);
  const kpe::MotionBatch batch = reader.read(0, files, pool);
  for (int64_t k = 0; k < files; ++k) {
    const float* pelvis = batch.joints.data() + batch.offsets[k] * kpe::kNumJoints * 3;
    const float want[3] = {npy_value(k, 0, 0, 0), -npy_value(k, 0, 0, 2), npy_value(k, 0, 0, 1)};
    for (int c = 0; c < 3; ++c)
      if (std::fabs(pelvis[c] - want[c]) > 1e-6f)
        kpe_bench::fail_check(kBench, path + ": sequence " + std::to_string(k) + " pelvis coordinate " +
                                          std::to_string(c) + " is " + std::to_string(pelvis[c]) +
                                          ", expected " + std::to_string(want[c]));
  }
}

// The best of `repeats` imports, after the first was checked by `check`.
template <class Check>
void time_import(const char* label, const kpe::ImportRequest& request, int repeats, Check check) {
  kpe::ImportSummary best = kpe::run_import(request);
  check(best);
  for (int r = 1; r < repeats; ++r) {
    const kpe::ImportSummary s = kpe::run_import(request);
    if (s.seconds < best.seconds) best = s;
  }
  std::printf("%-28s %6lld files %9lld frames  %8.3f s  %9.1f files/s  %7.3f M frames/s\n", label,
              static_cast<long long>(best.files), static_cast<long long>(best.frames), best.seconds,
              best.files / best.seconds, best.frames / best.seconds / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::printf(
        "usage: bench_import WORKDIR [NPY_FILES [REPEATS]]\n"
        "Times `kpe import` on all cores (best of REPEATS, default 3): the Bandai-Namco BVH files in\n"
        "%s/motion-samples/bvh/bandai-namco (skipped when absent), and NPY_FILES (default 4000)\n"
        "HumanML3D joint .npy files [%lld, 22, 3] written to WORKDIR. Prints files/s and frames/s.\n",
        KPE_SHARED_DIR, static_cast<long long>(kNpyFrames));
    return argc < 2 ? 1 : 0;
  }
  const fs::path work = argv[1];
  const int64_t npy_files = argc > 2 ? std::max(1, std::atoi(argv[2])) : 4000;
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  fs::create_directories(work);

  const fs::path bandai = fs::path(KPE_SHARED_DIR) / "motion-samples" / "bvh" / "bandai-namco";
  if (fs::exists(bandai)) {
    int64_t files = 0;
    const int64_t frames = declared_bvh_frames(bandai, files);
    kpe::ImportRequest request;
    request.sources = {bandai.string()};
    request.output = (work / "bandai.h5").string();
    request.force = request.quiet = true;
    time_import("bandai-namco bvh", request, repeats, [&](const kpe::ImportSummary& s) {
      if (!s.failures.empty() || s.sequences != files || s.frames != frames)
        kpe_bench::fail_check(kBench, "bandai-namco: " + std::to_string(s.sequences) + " sequences of " +
                                          std::to_string(s.frames) + " frames, expected " +
                                          std::to_string(files) + " of " + std::to_string(frames));
    });
  } else {
    std::printf("bandai-namco bvh: skipped (no %s)\n", bandai.c_str());
  }

  write_npy_folder(work / "npy", npy_files);
  kpe::ImportRequest request;
  request.sources = {(work / "npy").string()};
  request.output = (work / "npy.h5").string();
  request.force = request.quiet = true;
  time_import("humanml3d npy [60, 22, 3]", request, repeats,
              [&](const kpe::ImportSummary&) { check_npy_corpus(request.output, npy_files); });
  fs::remove_all(work / "npy");
  return 0;
}
