// kpe.describe: one KP sequence as phrase runs and text, as `kpe describe`
// words it.
#include <cmath>

#include "engine/base/error.h"
#include "engine/base/number_text.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "host/describe/describe_run.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

constexpr const char* kContext = "kpe.describe";

[[noreturn]] void throw_not_a_kp_value(int64_t index, const std::string& value) {
  throw InputError(std::string(kContext) + ": kp frame " + std::to_string(index / kNumPhrases) + " column " +
                   std::to_string(index % kNumPhrases) + ": " + value + " is not a KP value (-1, 0 or 1)");
}

// Every value of kp is -1, 0 or 1: the runs are read as signs, so 7 would
// count as +1. A kp of another dtype must also have converted exactly (0.5
// becomes 0 and uint8 255 becomes -1 otherwise).
void check_kp_values(const py::object& kp_object, const py::array_t<int8_t, py::array::c_style>& kp) {
  if (!(py::isinstance<py::array>(kp_object) && py::reinterpret_borrow<py::array>(kp_object).dtype().equal(kp.dtype()))) {
    const py::object original = py::module_::import("numpy").attr("asarray")(kp_object);
    const py::array changed = py::module_::import("numpy").attr("flatnonzero")(original.attr("__ne__")(kp));
    if (changed.size() > 0) {
      const auto index = changed.attr("__getitem__")(0).cast<int64_t>();
      throw_not_a_kp_value(index, py::str(original.attr("flat")[py::int_(index)]));
    }
  }
  const int8_t* values = kp.data();
  for (int64_t i = 0; i < kp.size(); ++i)
    if (values[i] < -1 || values[i] > 1) throw_not_a_kp_value(i, std::to_string(values[i]));
}

// The JSON of `kpe describe --json` for this one sequence, and its text;
// the package parses the JSON into dicts. `min_amplitude`: "TYPE=VALUE"
// each, as the command takes them; no `height`: the reference height.
// Without indicators the amplitude criteria fall back to sign, as the
// command's does for a KP file without them (the package warns).
py::tuple describe(const py::object& kp_object, double fps, int min_run, const py::object& indicators_object,
                   const std::string& skeleton, const std::string& profile, const std::string& criterion,
                   const std::vector<std::string>& min_amplitude, const std::optional<double>& height) {
  if (min_run < 1) throw Error(std::string(kContext) + ": min_run " + std::to_string(min_run) + " must be at least 1");
  CriterionSettings settings{criterion_from_id(criterion), min_run, {}};
  for (const std::string& m : min_amplitude) parse_min_amplitude(m, settings);
  if (indicators_object.is_none()) settings.criterion = Criterion::sign;
  if (height && !(std::isfinite(*height) && *height > 0))
    throw Error(std::string(kContext) + ": height " + number_text(*height) + " is not a positive number (metres)");
  if (!(fps > 0)) throw Error(std::string(kContext) + ": fps " + number_text(fps) + " is not a positive number");
  const auto kp = as_array<int8_t>(kp_object, kContext, "kp");
  if (kp.ndim() != 2 || kp.shape(1) != kNumPhrases)
    throw InputError(std::string(kContext) + ": kp must have shape [frames, " + std::to_string(kNumPhrases) + "]");
  check_kp_values(kp_object, kp);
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
                                         indicators_object.is_none() ? nullptr : indicators.data(), settings,
                                         height.value_or(kReferenceHeight), default_threshold(result.profile), fps);
    text = description_text(motion.description);
    json = describe_json(result);
  }
  return py::make_tuple(json, text);
}

}  // namespace

void bind_describe(py::module_& m) {
  using namespace py::literals;
  m.def("_describe", &describe, "kp"_a, "fps"_a, "min_run"_a, "indicators"_a, "skeleton"_a, "profile"_a,
        "criterion"_a, "min_amplitude"_a, "height"_a);
}

}  // namespace kpe::python
