// BVH import throughput: parsing (MB/s, frames/s) over the Bandai-Namco
// recordings in ../shared, and forward kinematics (frames/s, one core).
// Before timing, it checks its forward kinematics against a hand-computed
// case and stops if that fails.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/import/bvh_fk.h"
#include "engine/import/bvh_parser.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Root at (1, 2, 3) turned 90 degrees about z, child OFFSET (0, 2, 0): the
// child lies at (1 - 2, 2, 3) = (-1, 2, 3).
bool fk_matches_hand_computed() {
  const kpe::BvhMotion m = kpe::parse_bvh(
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "JOINT b\n{\nOFFSET 0 2 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 0 1\n}\n}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.0333333\n1 2 3 90 0 0 0 90 0\n",
      "check.bvh");
  const std::vector<float> w = kpe::bvh_world_positions(m);
  // End Site: b + Rz(90) Rx(90) (0, 0, 1) = b + Rz(90) (0, -1, 0) = b + (1, 0, 0).
  const float expected[] = {1, 2, 3, -1, 2, 3, 0, 2, 3};
  for (int i = 0; i < 9; ++i)
    if (std::fabs(w[i] - expected[i]) > 1e-5f) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) {
    std::printf(
        "usage: bench_import_bvh [repeats]\n"
        "Parses the Bandai-Namco BVH files in %s/motion-samples/bvh/bandai-namco (MB/s, frames/s)\n"
        "and times forward kinematics on them, on one core (frames/s); repeats (default 5) passes each.\n",
        KPE_SHARED_DIR);
    return 0;
  }
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  if (!fk_matches_hand_computed()) {
    std::fprintf(stderr, "bench_import_bvh: check failed: forward kinematics differs from the hand-computed case\n");
    return 1;
  }
  std::printf("forward kinematics matches the hand-computed case\n");

  const std::filesystem::path dir = std::filesystem::path(KPE_SHARED_DIR) / "motion-samples/bvh/bandai-namco";
  std::vector<std::string> texts;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".bvh") continue;
      std::ifstream in(e.path(), std::ios::binary);
      texts.emplace_back(std::string(std::istreambuf_iterator<char>(in), {}));
    }
  if (texts.empty()) {
    std::printf("no BVH files in %s: nothing to time\n", dir.c_str());
    return 0;
  }
  double bytes = 0;
  for (const auto& t : texts) bytes += static_cast<double>(t.size());

  std::vector<kpe::BvhMotion> motions;
  double best_parse = 1e30;
  int64_t frames = 0;
  for (int r = 0; r < repeats; ++r) {
    motions.clear();
    frames = 0;
    const auto start = std::chrono::steady_clock::now();
    for (const auto& t : texts) {
      motions.push_back(kpe::parse_bvh(t, "bench.bvh"));
      frames += motions.back().frames;
    }
    best_parse = std::min(best_parse, seconds_since(start));
  }
  std::printf("parse: %zu files, %.1f MB, %lld frames: %.0f MB/s, %.2f M frames/s (best of %d)\n", texts.size(),
              bytes / 1e6, static_cast<long long>(frames), bytes / 1e6 / best_parse, frames / best_parse / 1e6,
              repeats);

  std::vector<float> out;
  double best_fk = 1e30;
  double checksum = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (const auto& m : motions) {
      out.resize(static_cast<size_t>(m.frames) * m.joints.size() * 3);
      kpe::bvh_world_positions(m, 0, m.frames, out.data());
      checksum += out[out.size() / 2];
    }
    best_fk = std::min(best_fk, seconds_since(start));
  }
  std::printf("forward kinematics: %zu joints (End Sites included), one core: %.2f M frames/s (best of %d; checksum %g)\n",
              motions.front().joints.size(), frames / best_fk / 1e6, repeats, checksum);
  return 0;
}
