// A motion-KP joint-space model (issue 20; docs/file-layouts.md "Joint-space
// model"): the motion VAE's and the KP VAE's encoders and decoders, and the
// normalisation of the motion representation (motion_representation.h) the
// networks were trained on.
#pragma once

#include <string>
#include <vector>

#include "engine/decode/decoder_weights.h"
#include "engine/kp/catalog.h"
#include "engine/encode/encoder_weights.h"

namespace kpe::joint {

inline constexpr int kKpDim = kNumPhrases;

struct JointSpaceModel {
  encode::EncoderWeights motion_encoder, kp_encoder;  // E_m, E_p
  decode::DecoderWeights motion_decoder, kp_decoder;  // D_m, D_p
  std::vector<float> mean, std;  // [kFeatureDim]: x = (features - mean) / std
  std::string skeleton;          // of the training corpus
  std::string kp_profile = "paper";

  int d_model() const { return motion_encoder.config.d_model; }
};

// Throws InputError "CONTEXT: ..." unless the encoders read kFeatureDim
// (motion) and kKpDim (KP) columns and have logvar, the decoders write the
// same, every network has the same d_model, and mean and std hold
// kFeatureDim finite values, std's positive.
void check_model(const JointSpaceModel& model, const std::string& context);

}  // namespace kpe::joint
