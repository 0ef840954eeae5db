// kpe.describe: one KP sequence as phrase runs and text, as `kpe describe`
// words it.
#include "engine/base/error.h"
#include "engine/motion/skeleton.h"
#include "host/kpg/describe_run.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

constexpr const char* kContext = "kpe.describe";

// The JSON of `kpe describe --json` for this one sequence, and its text;
// the package parses the JSON into dicts.
py::tuple describe(const py::object& kp_object, double fps, int min_run, const py::object& indicators_object,
                   const std::string& skeleton, const std::string& profile) {
  if (min_run < 1) throw Error(std::string(kContext) + ": min_run " + std::to_string(min_run) + " must be at least 1");
  if (!(fps > 0)) throw Error(std::string(kContext) + ": fps " + std::to_string(fps) + " is not a positive number");
  const auto kp = as_array<int8_t>(kp_object, kContext, "kp");
  if (kp.ndim() != 2 || kp.shape(1) != kNumPhrases)
    throw InputError(std::string(kContext) + ": kp must have shape [frames, " + std::to_string(kNumPhrases) + "]");
  py::array_t<float, py::array::c_style> indicators;
  if (!indicators_object.is_none()) {
    indicators = as_array<float>(indicators_object, kContext, "indicators");
    if (indicators.ndim() != 2 || indicators.shape(0) != kp.shape(0) || indicators.shape(1) != kNumPhrases)
      throw InputError(std::string(kContext) + ": indicators must have the shape of kp");
  }
  DescribeResult result;
  result.profile = profile_from_id(profile);
  result.available = phrase_availability(skeleton_by_name(skeleton), Catalog::get(result.profile));
  DescribedMotion& motion = result.motions.emplace_back();
  std::string text, json;
  {
    py::gil_scoped_release release;
    motion.description = describe_motion({kp.data(), kp.shape(0)}, Catalog::get(result.profile), result.available,
                                         indicators_object.is_none() ? nullptr : indicators.data(), min_run, fps);
    text = description_text(motion.description);
    json = describe_json(result);
  }
  return py::make_tuple(json, text);
}

}  // namespace

void bind_describe(py::module_& m) {
  using namespace py::literals;
  m.def("_describe", &describe, "kp"_a, "fps"_a, "min_run"_a, "indicators"_a, "skeleton"_a, "profile"_a);
}

}  // namespace kpe::python
