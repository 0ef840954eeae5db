// Forward-kinematics throughput of BodyModel::pose_frames_into on a 55-joint
// SMPL-X kinematic tree (the smplx package's parents), with random
// axis-angle poses of up to pi per joint. Before timing, one pose is checked
// against its closed form: a 90-degree root rotation about z plus a
// translation takes every joint k to J0 + Rz (Jk - J0) + trans.
// Usage: bench_body_model [frames (100000)] [repeats (5)]
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/import/body_model.h"

namespace {

constexpr int kJoints = 55;
constexpr int kBetas = 10;
constexpr int kParents[kJoints] = {-1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  9,
                                   9,  12, 13, 14, 16, 17, 18, 19, 15, 15, 15, 20, 25, 26,
                                   20, 28, 29, 20, 31, 32, 20, 34, 35, 20, 37, 38, 21, 40,
                                   41, 21, 43, 44, 21, 46, 47, 21, 49, 50, 21, 52, 53};

// One vertex per joint, regressed by the identity: rest joint k is vertex k,
// a small offset from its parent.
kpe::NamedArrays smplx_tree() {
  kpe::NamedArrays a;
  kpe::Array& v = a["v_template"];
  v.shape = {kJoints, 3};
  v.data.resize(kJoints * 3);
  v.data[2] = 1.0;
  for (int k = 1; k < kJoints; ++k)
    for (int c = 0; c < 3; ++c)
      v.data[k * 3 + c] = v.data[kParents[k] * 3 + c] + 0.1 * std::sin(k * 1.7 + c * 2.3);
  a["shapedirs"] = {{kJoints, 3, kBetas}, std::vector<double>(kJoints * 3 * kBetas, 0.01)};
  kpe::Array& r = a["J_regressor"];
  r.shape = {kJoints, kJoints};
  r.data.assign(kJoints * kJoints, 0.0);
  for (int k = 0; k < kJoints; ++k) r.data[k * kJoints + k] = 1.0;
  kpe::Array& t = a["kintree_table"];
  t.shape = {2, kJoints};
  for (int row = 0; row < 2; ++row)
    for (int k = 0; k < kJoints; ++k) t.data.push_back(row == 0 ? kParents[k] : k);
  return a;
}

// CPU seconds of this thread: the machine is shared, so frames per CPU
// second tells the cost apart from the wait for a core.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

bool check_root_rotation(const kpe::BodyModel& model, const std::vector<double>& rest) {
  std::vector<double> pose(kJoints * 3, 0.0);
  pose[2] = std::numbers::pi / 2;
  const double trans[3] = {0.5, -2.0, 0.25};
  std::vector<double> out(kJoints * 3);
  model.pose_frame(rest.data(), pose.data(), trans, out.data());
  double worst = 0.0;
  for (int k = 0; k < kJoints; ++k) {
    const double d[3] = {rest[k * 3] - rest[0], rest[k * 3 + 1] - rest[1], rest[k * 3 + 2] - rest[2]};
    const double want[3] = {rest[0] - d[1] + trans[0], rest[1] + d[0] + trans[1], rest[2] + d[2] + trans[2]};
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(out[k * 3 + c] - want[c]));
  }
  std::printf("check: 90-degree root rotation, largest joint error %.2e m\n", worst);
  return worst < 1e-12;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::printf("usage: bench_body_model [frames (100000)] [repeats (5)]\n");
    return 0;
  }
  const int64_t frames = argc > 1 ? std::atoll(argv[1]) : 100000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  const kpe::BodyModel model(smplx_tree(), "synthetic SMPL-X tree");
  const std::vector<double> rest = model.rest_joints(std::vector<double>(kBetas, 0.5));
  if (!check_root_rotation(model, rest)) {
    std::fprintf(stderr, "bench_body_model: forward kinematics disagree with the closed form\n");
    return 1;
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi / std::sqrt(3.0), std::numbers::pi / std::sqrt(3.0));
  std::vector<double> poses(static_cast<size_t>(frames) * kJoints * 3), trans(static_cast<size_t>(frames) * 3);
  for (double& p : poses) p = angle(rng);
  for (double& t : trans) t = angle(rng);
  // Into one buffer, as a bulk import fills its batch.
  std::vector<float> joints(static_cast<size_t>(frames) * kJoints * 3);
  double best = 1e30, best_cpu = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    model.pose_frames_into(rest, poses, trans, frames, kJoints * 3, joints.data());
    best_cpu = std::min(best_cpu, thread_cpu_seconds() - cpu0);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("fk smplx J=%d frames=%lld, 1 thread, float32 out: best %.4f s wall, %.2f M frames/s; "
              "%.2f M frames per CPU second\n",
              kJoints, static_cast<long long>(frames), best, frames / best / 1e6, frames / best_cpu / 1e6);
  return 0;
}
