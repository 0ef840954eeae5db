// Shared helpers of the engine test suites: hand-built poses in KP form, the
// reference-data folder, running the CPU extractor, finding catalog columns.
// Nothing here evaluates a phrase: expected values come from each test.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/kp/extract_cpu.h"
#include "engine/motion/joints.h"
#include "engine/motion/motion.h"

namespace kpe_test {

using kpe::Joint;

inline std::filesystem::path shared_dir() { return std::filesystem::path(KPE_SHARED_DIR); }
inline std::filesystem::path reference_dir() { return shared_dir() / "kp-reference"; }

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

using Vec = std::array<double, 3>;

inline Vec operator+(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec operator-(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec operator*(double s, const Vec& a) { return {s * a[0], s * a[1], s * a[2]}; }

// One frame of the 17 KP joints in double precision.
struct Pose {
  std::array<Vec, kpe::kNumJoints> x{};
  Vec& operator[](Joint j) { return x[kpe::index(j)]; }
  const Vec& operator[](Joint j) const { return x[kpe::index(j)]; }
};

// A standing pose facing +y (right hip at +x of the left hip, so the right
// axis is +x and forward = z x x = +y), pelvis at (0, 0, 1), arms straight out
// sideways. Every coordinate difference that is not exactly 0 is >= 0.01.
inline Pose base_pose() {
  Pose p;
  p[Joint::pelvis] = {0.0, 0.0, 1.0};
  p[Joint::left_hip] = {-0.1, 0.0, 0.95};
  p[Joint::right_hip] = {0.1, 0.0, 0.95};
  p[Joint::left_knee] = {-0.11, 0.02, 0.5};
  p[Joint::right_knee] = {0.12, 0.03, 0.52};
  p[Joint::left_foot] = {-0.13, 0.1, 0.05};
  p[Joint::right_foot] = {0.14, 0.11, 0.06};
  p[Joint::neck] = {0.0, -0.02, 1.5};
  p[Joint::left_shoulder] = {-0.2, -0.03, 1.45};
  p[Joint::right_shoulder] = {0.2, -0.03, 1.44};
  p[Joint::head] = {0.0, 0.05, 1.65};
  p[Joint::left_elbow] = {-0.45, -0.03, 1.45};
  p[Joint::right_elbow] = {0.45, -0.03, 1.44};
  p[Joint::left_wrist] = {-0.7, -0.03, 1.45};
  p[Joint::right_wrist] = {0.7, -0.03, 1.44};
  p[Joint::left_eye] = {-0.03, 0.12, 1.7};
  p[Joint::right_eye] = {0.03, 0.12, 1.71};
  return p;
}

// Rotation by `yaw` radians about +z (through the origin), then translation.
inline Pose yawed(const Pose& p, double yaw, const Vec& shift = {0, 0, 0}) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Pose out;
  for (int j = 0; j < kpe::kNumJoints; ++j) {
    const Vec& v = p.x[j];
    out.x[j] = Vec{c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]} + shift;
  }
  return out;
}

inline Pose translated(const Pose& p, const Vec& shift) {
  Pose out;
  for (int j = 0; j < kpe::kNumJoints; ++j) out.x[j] = p.x[j] + shift;
  return out;
}

// [T, 17, 3] float32 array of the poses.
inline std::vector<float> to_floats(const std::vector<Pose>& poses) {
  std::vector<float> out;
  out.reserve(poses.size() * kpe::kNumJoints * 3);
  for (const Pose& p : poses)
    for (const Vec& v : p.x)
      for (double c : v) out.push_back(static_cast<float>(c));
  return out;
}

inline kpe::MotionBatch batch_of(const std::vector<std::vector<Pose>>& sequences) {
  kpe::MotionBatch batch;
  for (size_t n = 0; n < sequences.size(); ++n)
    batch.append("seq" + std::to_string(n), to_floats(sequences[n]));
  return batch;
}

struct KpResult {
  std::vector<int8_t> kp;        // [frames, 392]
  std::vector<float> indicators; // [frames, 392]
  int8_t cls(int64_t frame, int column) const { return kp[frame * kpe::kNumPhrases + column]; }
  float ind(int64_t frame, int column) const {
    return indicators[frame * kpe::kNumPhrases + column];
  }
};

inline KpResult run_cpu(const kpe::MotionView& view, kpe::Profile profile, double threshold,
                        std::vector<uint8_t> available = {}, int threads = 2,
                        bool with_indicators = true) {
  KpResult r;
  const size_t n = static_cast<size_t>(view.frames()) * kpe::kNumPhrases;
  // Garbage first: every output value must be written by the extractor.
  r.kp.assign(n, int8_t{0x55});
  if (with_indicators) r.indicators.assign(n, std::nanf(""));
  kpe::ThreadPool pool(threads);
  kpe::CpuExtractor cpu({profile, threshold, std::move(available)}, pool);
  cpu.extract(view, {r.kp.data(), with_indicators ? r.indicators.data() : nullptr});
  return r;
}

inline KpResult run_cpu(const kpe::MotionBatch& batch, kpe::Profile profile, double threshold,
                        std::vector<uint8_t> available = {}, int threads = 2,
                        bool with_indicators = true) {
  return run_cpu(kpe::view_of(batch), profile, threshold, std::move(available), threads,
                 with_indicators);
}

inline KpResult run_cpu(const kpe::MotionBatch& batch, kpe::Profile profile) {
  return run_cpu(batch, profile, kpe::default_threshold(profile));
}

// Column of the phrase with this id; -1 if none.
inline int find_column(const kpe::Catalog& catalog, const std::string& id) {
  for (int c = 0; c < catalog.size(); ++c)
    if (catalog[c].id() == id) return c;
  return -1;
}

inline int column(const kpe::Catalog& catalog, const std::string& id) {
  const int c = find_column(catalog, id);
  EXPECT_GE(c, 0) << "no phrase " << id;
  return c < 0 ? 0 : c;
}

inline int column(kpe::Profile profile, const std::string& id) {
  return column(kpe::Catalog::get(profile), id);
}

inline int class_of(double s, double threshold) {
  if (std::fabs(s) < threshold) return 0;
  return s > 0 ? 1 : -1;
}

inline constexpr kpe::Profile kProfiles[] = {kpe::Profile::paper, kpe::Profile::official};

// The HumanML3D sample clips present under motion-samples/humanml3d.
inline std::vector<std::filesystem::path> humanml3d_samples() {
  std::vector<std::filesystem::path> paths;
  const auto dir = shared_dir() / "motion-samples" / "humanml3d";
  if (!std::filesystem::is_directory(dir)) return paths;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".npy") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace kpe_test
