#include "engine/joint/joint_space_model.h"

#include <cmath>

#include "engine/base/error.h"
#include "engine/joint/motion_representation.h"

namespace kpe::joint {
namespace {

void check_width(int width, int expected, const std::string& context, const char* item) {
  if (width != expected)
    throw InputError(context + ": " + item + " has " + std::to_string(width) + ", the joint space needs " +
                     std::to_string(expected));
}

}  // namespace

void check_model(const JointSpaceModel& m, const std::string& context) {
  check_width(m.motion_encoder.config.input_dim, kFeatureDim, context, "/motion_encoder attribute input_dim");
  check_width(m.kp_encoder.config.input_dim, kKpDim, context, "/kp_encoder attribute input_dim");
  check_width(m.motion_decoder.config.output_dim, kFeatureDim, context, "/motion_decoder attribute output_dim");
  check_width(m.kp_decoder.config.output_dim, kKpDim, context, "/kp_decoder attribute output_dim");
  const int d = m.d_model();
  check_width(m.kp_encoder.config.d_model, d, context, "/kp_encoder attribute d_model (the motion encoder's)");
  check_width(m.motion_decoder.config.d_model, d, context, "/motion_decoder attribute d_model (the encoders')");
  check_width(m.kp_decoder.config.d_model, d, context, "/kp_decoder attribute d_model (the encoders')");
  if (!m.motion_encoder.config.has_logvar || !m.kp_encoder.config.has_logvar)
    throw InputError(context + ": the joint space's encoders are VAE encoders (mu_token and logvar_token)");
  for (const auto* v : {&m.mean, &m.std}) {
    const char* name = v == &m.mean ? "/mean" : "/std";
    check_width(static_cast<int>(v->size()), kFeatureDim, context, v == &m.mean ? "/mean's length" : "/std's length");
    for (size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i]) || (v == &m.std && !((*v)[i] > 0)))
        throw InputError(context + ": " + name + "[" + std::to_string(i) + "] is " + std::to_string((*v)[i]) +
                         (v == &m.std ? ", not a positive number" : ", not a finite number"));
  }
}

}  // namespace kpe::joint
