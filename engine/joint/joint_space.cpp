#include "engine/joint/joint_space.h"

#include "engine/joint/motion_representation.h"

namespace kpe::joint {

std::vector<int64_t> lengths_of(std::span<const int64_t> offsets) {
  std::vector<int64_t> lengths;
  for (size_t s = 0; s + 1 < offsets.size(); ++s) lengths.push_back(offsets[s + 1] - offsets[s]);
  return lengths;
}

JointSpace::JointSpace(const JointSpaceModel& model, NetworkFactory factory)
    : model_(model), factory_(std::move(factory)) {}

JointSpace::~JointSpace() = default;

std::string JointSpace::device_name() { return encoder(true).device_name(); }

encode::Encoder& JointSpace::encoder(bool motion) {
  std::unique_ptr<encode::Encoder>& e = encoders_[motion];
  if (!e) e = factory_.encoder(motion ? model_.motion_encoder : model_.kp_encoder);
  return *e;
}

decode::Decoder& JointSpace::decoder(bool motion, Memory given) {
  const bool both = given == Memory::both;
  std::unique_ptr<decode::Decoder>& d = decoders_[motion][both];
  if (!d) d = factory_.decoder(motion ? model_.motion_decoder : model_.kp_decoder, both ? 2 : 1);
  return *d;
}

std::vector<float> JointSpace::encode_motion(std::span<const float> features, std::span<const int64_t> offsets) {
  std::vector<float> x(features.begin(), features.end());
  for (size_t i = 0; i < x.size(); ++i) x[i] = (x[i] - model_.mean[i % kFeatureDim]) / model_.std[i % kFeatureDim];
  std::vector<float> mu((offsets.size() - 1) * model_.d_model());
  encoder(true).encode({x, offsets, {}}, mu.data(), nullptr);
  return mu;
}

std::vector<float> JointSpace::encode_kp(std::span<const float> kp, std::span<const int64_t> offsets) {
  std::vector<float> mu((offsets.size() - 1) * model_.d_model());
  encoder(false).encode({kp, offsets, {}}, mu.data(), nullptr);
  return mu;
}

std::vector<float> JointSpace::memory_of(std::span<const float> z_m, std::span<const float> z_p, int64_t d) {
  if (z_m.empty()) return {z_p.begin(), z_p.end()};
  if (z_p.empty()) return {z_m.begin(), z_m.end()};
  std::vector<float> memory(z_m.size() * 2);
  for (size_t s = 0; s < z_m.size() / d; ++s) {
    std::copy_n(z_m.begin() + s * d, d, memory.begin() + 2 * s * d);
    std::copy_n(z_p.begin() + s * d, d, memory.begin() + (2 * s + 1) * d);
  }
  return memory;
}

std::vector<float> JointSpace::decode(bool motion, std::span<const float> memory, Memory given,
                                      std::span<const int64_t> lengths) {
  int64_t frames = 0;
  for (int64_t l : lengths) frames += l;
  decode::Decoder& d = decoder(motion, given);
  std::vector<float> out(frames * d.config().output_dim);
  d.decode({memory, lengths, {}}, out.data());
  return out;
}

std::vector<float> JointSpace::decode_motion(std::span<const float> memory, Memory given,
                                             std::span<const int64_t> lengths) {
  std::vector<float> x = decode(true, memory, given, lengths);
  for (size_t i = 0; i < x.size(); ++i) x[i] = x[i] * model_.std[i % kFeatureDim] + model_.mean[i % kFeatureDim];
  return x;
}

std::vector<float> JointSpace::decode_kp(std::span<const float> memory, Memory given,
                                         std::span<const int64_t> lengths) {
  return decode(false, memory, given, lengths);
}

std::vector<float> JointSpace::interpolate(std::span<const float> features, std::span<const float> kp,
                                           std::span<const uint8_t> kept, std::span<const int64_t> offsets,
                                           std::vector<float>* estimated_kp) {
  const int64_t d = model_.d_model();
  const std::vector<int64_t> lengths = lengths_of(offsets);
  const std::vector<float> z_m = encode_motion(features, offsets);
  const std::vector<float> z_p = encode_kp(kp, offsets);
  const std::vector<float> values = decode_kp(memory_of(z_m, z_p, d), Memory::both, lengths);
  std::vector<float> estimate(kp.begin(), kp.end());
  std::vector<int8_t> classes(values.size());
  decode::classify_outputs(values, kKpClassThreshold, classes.data());
  for (size_t i = 0; i < estimate.size(); ++i)
    if (!kept[i]) estimate[i] = classes[i];
  const std::vector<float> z_p_estimated = encode_kp(estimate, offsets);
  if (estimated_kp) *estimated_kp = std::move(estimate);
  return decode_motion(memory_of(z_m, z_p_estimated, d), Memory::both, lengths);
}

}  // namespace kpe::joint
