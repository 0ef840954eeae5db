// `kpe reconstruct`, `kpe interpolate` and `kpe modify`: a corpus through a
// joint-space model (host/joint/joint_space_file.h) in batches of sequences
// (host/joint/joint_batch.h), on the CPU or a Vulkan device. The output is a
// corpus with the input's names, texts, frame counts and rates, in KP form
// (skeleton kp17, metres, z up), or for reconstruct --kp a KP file as `kpe
// extract` writes it (30 fps). Every input (model, corpus, skeleton, mask,
// edits, lengths) is checked before the output is created; the output
// appears whole or not at all.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kpe {

enum class JointCommand { reconstruct, interpolate, modify };

struct JointRequest {
  JointCommand command = JointCommand::reconstruct;
  std::string corpus, output, model;
  std::string device = "auto";
  bool kp = false;                      // reconstruct: KP -> z_p -> KP
  std::optional<double> mask_ratio;     // interpolate
  uint64_t seed = 0;
  std::string mask_file;                // interpolate
  std::vector<std::string> edits;       // modify
  int64_t batch = 64;                   // sequences per model call
  int threads = 0;
  bool force = false, quiet = false;
};

struct JointSummary {
  int64_t sequences = 0, frames = 0, batches = 0;
  std::string device;
  double seconds = 0;
};

JointSummary run_joint(const JointRequest& request);

}  // namespace kpe
