#include "host/joint/joint_space_file.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/decode/decoder_file.h"
#include "host/decode/h5_arrays.h"
#include "host/encode/encoder_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe {
namespace {

std::vector<float> vector_of(hid_t file, const char* name, const std::string& path) {
  decode::Tensor t = read_float_array(file, name, path);
  if (t.shape.size() != 1)
    throw InputError(path + ": /" + name + " has " + std::to_string(t.shape.size()) + " dimensions, expected 1 [51]");
  return std::move(t.values);
}

}  // namespace

joint::JointSpaceModel read_joint_space(const std::string& path) {
  joint::JointSpaceModel m;
  // The groups first: a file missing a network is refused by name before any tensor is read.
  {
    Hdf5Lock lock;
    Hdf5Input input = open_hdf5_file(path);
    const H5Handle& file = input.file;
    for (const char* group : {"motion_encoder", "kp_encoder", "motion_decoder", "kp_decoder", "mean", "std"})
      if (!has_link(file.get(), group))
        throw InputError(path + ": missing /" + group + " (a joint-space model has /motion_encoder, /kp_encoder, "
                         "/motion_decoder, /kp_decoder, /mean and /std)");
    m.mean = vector_of(file.get(), "mean", path);
    m.std = vector_of(file.get(), "std", path);
    m.skeleton = read_string_attribute(file.get(), "skeleton", path, &input.inventory);
    m.kp_profile = read_optional_string_attribute(file.get(), "kp_profile", path, &input.inventory).value_or("paper");
    // The commands extract the model's KP with the paper profile: a model of
    // another profile's columns would read and edit the wrong ones.
    if (m.kp_profile != "paper")
      throw InputError(path + ": attribute kp_profile " + shown_text(m.kp_profile) +
                       ": the joint space runs on the paper profile's KP (\"paper\")");
  }
  m.motion_encoder = read_encoder_weights(path, "motion_encoder");
  m.kp_encoder = read_encoder_weights(path, "kp_encoder");
  m.motion_decoder = read_decoder_weights(path, "motion_decoder");
  m.kp_decoder = read_decoder_weights(path, "kp_decoder");
  joint::check_model(m, path);
  return m;
}

}  // namespace kpe
