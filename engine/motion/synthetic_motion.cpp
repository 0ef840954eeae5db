#include "engine/motion/synthetic_motion.h"

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>

namespace kpe {
namespace {

using Vec3 = Eigen::Vector3d;

// Gait parameters drawn once per sequence.
struct Gait {
  double speed, cadence, stride, arm_swing, knee_bend, turn_rate, bob, phase0;
  double idle_from, idle_to;  // a stretch (as a fraction of the sequence) standing still
};

Gait draw_gait(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Gait g;
  g.speed = 0.4 + 1.4 * u(rng);
  g.cadence = 0.8 + 1.2 * u(rng);  // steps per second
  g.stride = 0.25 + 0.35 * u(rng);
  g.arm_swing = 0.2 + 0.6 * u(rng);
  g.knee_bend = 0.3 + 0.7 * u(rng);
  g.turn_rate = -0.6 + 1.2 * u(rng);  // rad/s
  g.bob = 0.01 + 0.03 * u(rng);
  g.phase0 = 6.283185307179586 * u(rng);
  g.idle_from = u(rng);
  g.idle_to = g.idle_from + 0.3 * u(rng);
  return g;
}

// Point on a limb of length `length` hanging from `top`, swung forward by `angle`.
Vec3 swing(const Vec3& top, double length, double angle) {
  return top + length * Vec3(0.0, std::sin(angle), -std::cos(angle));
}

void pose(const Gait& g, double phase, double activity, Vec3 (&j)[kNumJoints]) {
  const double s = std::sin(phase), c = std::cos(phase);
  const double height = 0.95 + activity * g.bob * std::cos(2 * phase);
  auto at = [&](Joint joint) -> Vec3& { return j[index(joint)]; };
  at(Joint::pelvis) = Vec3(0, 0, height);
  at(Joint::left_hip) = Vec3(-0.1, 0, height - 0.05);
  at(Joint::right_hip) = Vec3(0.1, 0, height - 0.05);
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;  // legs in antiphase
    const double thigh = activity * g.stride * sign * s;
    const double bend = activity * g.knee_bend * std::max(0.0, sign * std::sin(phase + 0.6));
    const Joint hip = side == 0 ? Joint::left_hip : Joint::right_hip;
    const Joint knee = side == 0 ? Joint::left_knee : Joint::right_knee;
    const Joint foot = side == 0 ? Joint::left_foot : Joint::right_foot;
    at(knee) = swing(at(hip), 0.45, thigh);
    at(foot) = swing(at(knee), 0.42, thigh - bend) + Vec3(0, 0.12, 0);
    const double arm = -activity * g.arm_swing * sign * s;
    const double x = side == 0 ? -0.18 : 0.18;
    const Joint shoulder = side == 0 ? Joint::left_shoulder : Joint::right_shoulder;
    const Joint elbow = side == 0 ? Joint::left_elbow : Joint::right_elbow;
    const Joint wrist = side == 0 ? Joint::left_wrist : Joint::right_wrist;
    at(shoulder) = Vec3(x, 0, height + 0.45);
    at(elbow) = swing(at(shoulder), 0.29, arm);
    at(wrist) = swing(at(elbow), 0.26, arm + 0.3 + 0.2 * activity * c);
  }
  at(Joint::neck) = Vec3(0, 0.01, height + 0.52);
  at(Joint::head) = Vec3(0, 0.04, height + 0.66);
  at(Joint::left_eye) = Vec3(-0.03, 0.11, height + 0.69);
  at(Joint::right_eye) = Vec3(0.03, 0.11, height + 0.69);
}

}  // namespace

std::vector<float> synthetic_walk(int64_t frames, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Gait g = draw_gait(rng);
  std::normal_distribution<double> jitter(0.0, 0.002);
  std::vector<float> out(static_cast<size_t>(frames) * kNumJoints * 3);
  double heading = 0.0, phase = g.phase0;
  Vec3 root(0, 0, 0);
  for (int64_t f = 0; f < frames; ++f) {
    const double t = frames > 1 ? static_cast<double>(f) / (frames - 1) : 0.0;
    const double activity = (t >= g.idle_from && t < g.idle_to) ? 0.0 : 1.0;
    Vec3 joints[kNumJoints];
    pose(g, phase, activity, joints);
    const double ch = std::cos(heading), sh = std::sin(heading);
    for (int j = 0; j < kNumJoints; ++j) {
      const Vec3& p = joints[j];
      // Yaw about z: local forward (+y) turns with the heading.
      const Vec3 world(ch * p.x() - sh * p.y(), sh * p.x() + ch * p.y(), p.z());
      for (int a = 0; a < 3; ++a)
        out[(f * kNumJoints + j) * 3 + a] = static_cast<float>(root[a] + world[a] + jitter(rng));
    }
    const double dt = 1.0 / kKpFps;
    root += activity * g.speed * dt * Vec3(-sh, ch, 0.0);
    heading += activity * g.turn_rate * dt;
    phase += activity * 3.141592653589793 * g.cadence * dt;
  }
  return out;
}

namespace {

// Sequence after sequence of the corpus: its length and the seed of its
// walker, both drawn from the corpus's generator in that order.
template <class Each>
void draw_sequences(const SyntheticCorpusSpec& spec, Each&& each) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_int_distribution<int> length(spec.min_frames, spec.max_frames);
  for (int64_t n = 0; n < spec.sequences; ++n) {
    const int frames = length(rng);
    each(n, frames, rng());
  }
}

std::string walk_name(int64_t n) { return "walk_" + std::to_string(n); }

}  // namespace

int64_t synthetic_corpus_frames(const SyntheticCorpusSpec& spec) {
  int64_t total = 0;
  draw_sequences(spec, [&](int64_t, int frames, uint64_t) { total += frames; });
  return total;
}

void for_each_synthetic_sequence(const SyntheticCorpusSpec& spec, const SyntheticSequenceSink& sink) {
  draw_sequences(spec, [&](int64_t n, int frames, uint64_t seed) { sink(walk_name(n), synthetic_walk(frames, seed)); });
}

MotionBatch synthetic_corpus(const SyntheticCorpusSpec& spec) {
  MotionBatch batch;
  for_each_synthetic_sequence(spec, [&](const std::string& name, std::vector<float> joints) {
    batch.append(name, joints);
  });
  return batch;
}

}  // namespace kpe
