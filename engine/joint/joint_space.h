// The joint space's networks run as the paper uses them (issue 20), on any
// device: E_m and E_p give z_m and z_p (the posterior means), D_m and D_p
// decode from the memory [z_m], [z_p] or [z_m, z_p] (one or two tokens per
// sequence, in that order, as tools/train_joint_space.py trains them), and
// interpolate() chains them. Rows are packed sequences at the model's 15 fps
// (sequence s owns rows offsets[s] .. offsets[s+1]-1); motion rows are the
// representation's features (motion_representation.h), normalised here with
// the model's mean and std; KP rows are classes -1, 0, 1 as floats, 0 for a
// phrase that is unknown.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/decode/decoder.h"
#include "engine/encode/encoder.h"
#include "engine/joint/joint_space_model.h"

namespace kpe::joint {

// What the memory of a decoder holds, per sequence.
enum class Memory { motion, kp, both };  // [z_m], [z_p], [z_m, z_p]

// The device's networks, made on first use (a command that reconstructs
// motion never uploads the KP networks).
struct NetworkFactory {
  std::function<std::unique_ptr<encode::Encoder>(const encode::EncoderWeights&)> encoder;
  std::function<std::unique_ptr<decode::Decoder>(const decode::DecoderWeights&, int64_t memory_tokens)> decoder;
};

// The KP decoder's outputs are regressions onto -1, 0, 1 (an L1 loss on the
// classes): a value is class 0 below this magnitude, else its sign.
inline constexpr double kKpClassThreshold = 0.5;

class JointSpace {
 public:
  // `model` (checked) must outlive the joint space.
  JointSpace(const JointSpaceModel& model, NetworkFactory factory);
  ~JointSpace();

  std::string device_name();

  // mu of E_m over features (not normalised) [offsets.back(), kFeatureDim] -> [N, d].
  std::vector<float> encode_motion(std::span<const float> features, std::span<const int64_t> offsets);
  // mu of E_p over KP rows [offsets.back(), kKpDim] -> [N, d].
  std::vector<float> encode_kp(std::span<const float> kp, std::span<const int64_t> offsets);
  // z_m [N, d] and / or z_p [N, d] (an empty span for the one not given) as a
  // memory [N * tokens, d] in the order z_m, z_p.
  static std::vector<float> memory_of(std::span<const float> z_m, std::span<const float> z_p, int64_t d);
  // D_m: features (not normalised) [sum of lengths, kFeatureDim].
  std::vector<float> decode_motion(std::span<const float> memory, Memory given, std::span<const int64_t> lengths);
  // D_p: the KP decoder's values [sum of lengths, kKpDim] (classify with kKpClassThreshold).
  std::vector<float> decode_kp(std::span<const float> memory, Memory given, std::span<const int64_t> lengths);

  // The paper's procedure: z_m = E_m(features), z_p = E_p(kp); D_p([z_m,
  // z_p]) estimates the KP, whose classes replace every cell of `kp` that
  // `kept` does not mark (kept [rows, kKpDim], 1: the given class stays);
  // then D_m([z_m, E_p(estimated KP)]) is the motion. `estimated_kp`, when
  // not null, receives the estimated KP classes.
  std::vector<float> interpolate(std::span<const float> features, std::span<const float> kp,
                                 std::span<const uint8_t> kept, std::span<const int64_t> offsets,
                                 std::vector<float>* estimated_kp = nullptr);

 private:
  encode::Encoder& encoder(bool motion);
  decode::Decoder& decoder(bool motion, Memory given);
  std::vector<float> decode(bool motion, std::span<const float> memory, Memory given,
                            std::span<const int64_t> lengths);

  const JointSpaceModel& model_;
  NetworkFactory factory_;
  std::unique_ptr<encode::Encoder> encoders_[2];      // kp, motion
  std::unique_ptr<decode::Decoder> decoders_[2][2];   // [kp, motion][one token, two]
};

// lengths [N] of offsets [N + 1].
std::vector<int64_t> lengths_of(std::span<const int64_t> offsets);

}  // namespace kpe::joint
