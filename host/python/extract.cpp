// kpe.extract: NumPy motion -> int8 KP (and float32 indicators), written by
// the engine straight into arrays NumPy owns.
#include "host/python/bindings.h"
#include "host/python/motion_input.h"

namespace kpe::python {
namespace {

constexpr const char* kContext = "kpe.extract";

py::object extract(const py::object& joints, const std::optional<std::string>& skeleton, const py::object& fps,
                   const std::string& up_axis, const std::string& units, const py::object& offsets,
                   const py::object& lengths, const std::string& profile, std::optional<double> threshold,
                   const std::string& device, bool with_indicators, bool with_offsets, std::optional<int> threads) {
  const MotionInput input =
      motion_input(joints, offsets, lengths, py::none(), {skeleton.value_or(""), fps, up_axis, units}, kContext);
  const ExtractSettings settings = extract_settings(*input.skeleton, profile, threshold);
  std::optional<ThreadPool> own_pool;
  ThreadPool& pool = pool_for(threads, own_pool, kContext);
  py::array_t<int8_t> kp({input.kp_frames(), int64_t{kNumPhrases}});
  py::array_t<float> indicators;
  if (with_indicators) indicators = py::array_t<float>({input.kp_frames(), int64_t{kNumPhrases}});
  int8_t* kp_out = kp.mutable_data();
  float* indicators_out = with_indicators ? indicators.mutable_data() : nullptr;
  {
    py::gil_scoped_release release;
    extract_input(input, settings, device, pool, kp_out, indicators_out, kContext);
  }
  py::tuple out(1 + with_indicators + with_offsets);
  out[0] = kp;
  if (with_indicators) out[1] = indicators;
  if (with_offsets)
    out[out.size() - 1] = py::array_t<int64_t>(static_cast<py::ssize_t>(input.kp_offsets.size()), input.kp_offsets.data());
  if (out.size() == 1) return kp;
  return out;
}

}  // namespace

void bind_extract(py::module_& m) {
  using namespace py::literals;
  m.def("extract", &extract, "joints"_a, py::kw_only(), "skeleton"_a = py::none(), "fps"_a = 30.0, "up_axis"_a = "z",
        "units"_a = "m", "offsets"_a = py::none(), "lengths"_a = py::none(), "profile"_a = "paper",
        "threshold"_a = py::none(), "device"_a = "auto", "indicators"_a = false, "return_offsets"_a = false,
        "threads"_a = py::none(),
        R"doc(Extract Kinematic Phrases from motion.

joints: one sequence [T, J, 3]; a ragged batch [F, J, 3] with `offsets`
  ([N + 1] frame offsets, sequence n is frames offsets[n] .. offsets[n+1]-1);
  a list of [T, J, 3] arrays; or a padded batch [B, T, J, 3] with `lengths`
  ([B], sequence b is its first lengths[b] frames). C-contiguous float32 is
  read in place (a padded batch only when nothing is padded); any other
  dtype or layout is converted first (a copy), a list or a padded batch is
  concatenated (a copy). A copy larger than the memory this process can
  use (the machine's, or RLIMIT_AS) is refused before it is made (a
  broadcast view of a few bytes can declare terabytes). offsets and
  lengths must have an integer dtype: a float one is refused, not truncated.
skeleton: the joint layout of J: kp17, kp15, smplx, smpl, smplh, humanml3d;
  None (default): the one of J's joint count, as `kpe import` takes arrays
  (15 kp15, 17 kp17, 22 humanml3d, 24 smpl, 52 smplh, 25/55/127 smplx).
fps: the source rate, one number or one per sequence (a corpus's /fps,
  kpe.read_corpus's "rates"); up_axis ("z" or "y"), units ("m", "cm",
  "mm", "in"): the source form. Each sequence is conformed to KP form
  (metres, z up, 30 fps) from its own rate as `kpe extract` conforms a
  corpus. kp17 at 30 fps in metres with z up is extracted where it lies.
profile: "paper" (default) or "official"; threshold: the profile's when None.
device: "auto" (default: a GPU when there is one, else the CPU), "cpu",
  "vulkan" or "vulkan:N"; the KP are the same on each.
indicators: also return the float32 indicators.
return_offsets: also return the KP offsets, int64 [N + 1]: sequence n is
  kp[offsets[n]:offsets[n+1]].
threads: CPU threads for this call, at most 1024; None or 0: the module's
  pool of every core (threads=1 suits data-loader workers that run in
  parallel). Each thread reserves a stack (ulimit -s) of address space:
  a count the system cannot start is a kpe.DeviceError.

Returns kp, int8 [F30, 392] ({-1, 0, 1}; sequences concatenated at 30 fps,
in catalog column order); (kp, indicators) with indicators=True, (kp,
offsets) with return_offsets=True, (kp, indicators, offsets) with both.
The GIL is released while the engine works. Errors: kpe.InputError (bad
arrays or forms: fps, skeleton, units), kpe.UsageError (bad arguments),
kpe.DeviceError.)doc");
}

}  // namespace kpe::python
