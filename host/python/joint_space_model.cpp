// kpe.JointSpace: a joint-space model (host/joint/joint_space_file.h) loaded
// once, its networks on the device between calls, on the representation's
// 15 fps rows (kpe.motion_representation): encode, decode, interpolate and
// modify as the commands run them (engine/joint/feature_interpolation.h).
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "engine/base/error.h"
#include "engine/joint/feature_interpolation.h"
#include "engine/joint/kp_edit.h"
#include "engine/joint/masked_kp.h"
#include "engine/joint/motion_representation.h"
#include "host/joint/joint_space_file.h"
#include "host/joint/network_factory.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

using Rows = py::array_t<float, py::array::c_style | py::array::forcecast>;

class PyJointSpace {
 public:
  PyJointSpace(const std::filesystem::path& path, const std::string& device, std::optional<int> threads)
      : model_(read_joint_space(path.string())) {
    ThreadPool& pool = pool_for(threads, own_pool_, "kpe.JointSpace");
    space_ = std::make_unique<joint::JointSpace>(model_, network_factory(device, pool));
  }

  std::string device() { return space_->device_name(); }
  int d_model() const { return model_.d_model(); }
  std::string skeleton() const { return model_.skeleton; }

  py::dict encode(const py::object& motion, const py::object& kp, const py::object& offsets_object) {
    const char* context = "kpe.JointSpace.encode";
    if (motion.is_none() && kp.is_none()) throw InputError(std::string(context) + ": give motion, kp or both");
    std::optional<std::vector<int64_t>> offsets;
    py::dict out;
    for (const bool is_motion : {true, false}) {
      const py::object& given = is_motion ? motion : kp;
      if (given.is_none()) continue;
      const std::vector<float> x = rows_of(given, is_motion ? joint::kFeatureDim : joint::kKpDim, context,
                                           is_motion ? "motion" : "kp");
      const int64_t frames = static_cast<int64_t>(x.size()) / (is_motion ? joint::kFeatureDim : joint::kKpDim);
      if (!offsets) offsets = offsets_of(offsets_object, frames, context);
      check(x, *offsets, is_motion, context);
      std::vector<float> z;
      {
        py::gil_scoped_release release;
        std::lock_guard lock(busy_);
        z = is_motion ? space_->encode_motion(x, *offsets) : space_->encode_kp(x, *offsets);
      }
      out[is_motion ? "z_m" : "z_p"] = matrix(z, model_.d_model());
    }
    return out;
  }

  py::array_t<float> decode(const py::object& lengths_object, const py::object& z_m, const py::object& z_p,
                            const std::string& output) {
    const char* context = "kpe.JointSpace.decode";
    if (output != "motion" && output != "kp")
      throw InputError(std::string(context) + ": output must be 'motion' or 'kp', not '" + output + "'");
    const auto l = as_index_array(lengths_object, context, "lengths");
    const std::vector<int64_t> lengths(l.data(), l.data() + l.size());
    const int64_t n = static_cast<int64_t>(lengths.size()), d = model_.d_model();
    if (z_m.is_none() && z_p.is_none()) throw InputError(std::string(context) + ": give z_m, z_p or both");
    std::vector<float> m = z_m.is_none() ? std::vector<float>() : rows_of(z_m, d, context, "z_m");
    std::vector<float> p = z_p.is_none() ? std::vector<float>() : rows_of(z_p, d, context, "z_p");
    for (const auto* z : {&m, &p})
      if (!z->empty() && static_cast<int64_t>(z->size()) != n * d)
        throw InputError(std::string(context) + ": " + (z == &m ? "z_m" : "z_p") + " must be [" + std::to_string(n) +
                         ", " + std::to_string(d) + "] (one row per length)");
    for (int64_t len : lengths)
      if (len < 1 || len > model_.motion_decoder.config.max_length)
        throw InputError(std::string(context) + ": a length of " + std::to_string(len) + " is outside 1.." +
                         std::to_string(model_.motion_decoder.config.max_length));
    const joint::Memory given = m.empty() ? joint::Memory::kp : p.empty() ? joint::Memory::motion : joint::Memory::both;
    std::vector<float> out;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(busy_);
      const std::vector<float> memory = joint::JointSpace::memory_of(m, p, d);
      out = output == "motion" ? space_->decode_motion(memory, given, lengths)
                               : space_->decode_kp(memory, given, lengths);
    }
    return matrix(out, output == "motion" ? joint::kFeatureDim : joint::kKpDim);
  }

  py::dict interpolate(const py::object& motion, const py::object& kp, const py::object& known_object,
                       const py::object& offsets_object) {
    const char* context = "kpe.JointSpace.interpolate";
    Inputs in = inputs(motion, kp, offsets_object, context);
    const auto k = as_array<uint8_t>(known_object, context, "known");
    if (k.ndim() != 1 || k.shape(0) != in.frames())
      throw InputError(std::string(context) + ": known must be [" + std::to_string(in.frames()) + "] (one per row)");
    std::vector<uint8_t> known(k.data(), k.data() + k.size());
    for (uint8_t& v : known) v = v != 0;
    std::vector<uint8_t> kept = joint::mask_kp(in.kp, known);
    return run(in, known, kept, context);
  }

  py::dict modify(const py::object& motion, const py::object& kp, const py::object& offsets_object,
                  const std::vector<std::tuple<int64_t, std::string, int, int64_t, int64_t>>& edits) {
    const char* context = "kpe.JointSpace.modify";
    Inputs in = inputs(motion, kp, offsets_object, context);
    std::vector<uint8_t> known(in.frames(), 1);
    const Catalog& catalog = Catalog::get(profile_from_id(model_.kp_profile));
    std::vector<std::pair<joint::NamedPhrase, std::tuple<int64_t, int, int64_t, int64_t>>> resolved;
    for (const auto& [s, phrase, sign, first, last] : edits) {
      const int64_t count = static_cast<int64_t>(in.offsets.size()) - 1;
      if (s < 0 || s >= count)
        throw InputError(std::string(context) + ": edit of sequence " + std::to_string(s) + ", outside 0.." +
                         std::to_string(count - 1));
      const int64_t frames = in.offsets[s + 1] - in.offsets[s];
      if (first < 0 || first > last || last >= frames)
        throw InputError(std::string(context) + ": edit frames " + std::to_string(first) + ".." +
                         std::to_string(last) + " are outside sequence " + std::to_string(s) + " (frames 0.." +
                         std::to_string(frames - 1) + ")");
      if (sign < -1 || sign > 1) throw InputError(std::string(context) + ": a sign must be +1, -1 or 0");
      resolved.push_back({joint::find_phrase(phrase, catalog, context), {s, sign, first, last}});
      std::fill(known.begin() + in.offsets[s] + first, known.begin() + in.offsets[s] + last + 1, 0);
    }
    std::vector<uint8_t> kept = joint::mask_kp(in.kp, known);
    for (const auto& [named, edit] : resolved) {
      const auto [s, sign, first, last] = edit;
      joint::apply_kp_edit(in.kp, kept, in.offsets[s] + first, in.offsets[s] + last + 1, named.column,
                           sign * named.wording);
    }
    return run(in, known, kept, context);
  }

 private:
  struct Inputs {
    std::vector<float> motion, kp;
    std::vector<int64_t> offsets;
    int64_t frames() const { return offsets.back(); }
  };

  static std::vector<float> rows_of(const py::object& object, int width, const char* context, const char* name) {
    const auto a = as_array<float>(object, context, name);
    if (a.ndim() != 2 || a.shape(1) != width)
      throw InputError(std::string(context) + ": " + name + " must be [rows, " + std::to_string(width) + "]");
    return {a.data(), a.data() + a.size()};
  }

  static std::vector<int64_t> offsets_of(const py::object& offsets, int64_t frames, const char* context) {
    if (offsets.is_none()) return {0, frames};
    const auto o = as_index_array(offsets, context, "offsets");
    if (o.ndim() != 1) throw InputError(std::string(context) + ": offsets must have shape [sequences + 1]");
    return {o.data(), o.data() + o.size()};
  }

  void check(const std::vector<float>& x, const std::vector<int64_t>& offsets, bool motion, const char* context) {
    encode::check_inputs({x, offsets, {}}, motion ? model_.motion_encoder.config : model_.kp_encoder.config, context);
  }

  Inputs inputs(const py::object& motion, const py::object& kp, const py::object& offsets, const char* context) {
    Inputs in{rows_of(motion, joint::kFeatureDim, context, "motion"), rows_of(kp, joint::kKpDim, context, "kp"), {}};
    in.offsets = offsets_of(offsets, static_cast<int64_t>(in.motion.size()) / joint::kFeatureDim, context);
    check(in.motion, in.offsets, true, context);
    check(in.kp, in.offsets, false, context);
    return in;
  }

  py::dict run(const Inputs& in, const std::vector<uint8_t>& known, const std::vector<uint8_t>& kept,
               const char* context) {
    for (size_t s = 0; s + 1 < in.offsets.size(); ++s)
      if (std::find(known.begin() + in.offsets[s], known.begin() + in.offsets[s + 1], 1) ==
          known.begin() + in.offsets[s + 1])
        throw InputError(std::string(context) + ": sequence " + std::to_string(s) + " has no known frame");
    std::vector<float> motion, estimated;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(busy_);
      motion = joint::interpolate_features(*space_, in.motion, in.kp, kept, known, in.offsets, &estimated);
    }
    py::dict out;
    out["motion"] = matrix(motion, joint::kFeatureDim);
    out["kp"] = matrix(estimated, joint::kKpDim);
    return out;
  }

  static py::array_t<float> matrix(const std::vector<float>& v, int64_t width) {
    py::array_t<float> a({static_cast<int64_t>(v.size()) / width, width});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  }

  joint::JointSpaceModel model_;  // before the space, which reads it
  std::optional<ThreadPool> own_pool_;
  std::unique_ptr<joint::JointSpace> space_;
  std::mutex busy_;
};

}  // namespace

void bind_joint_space_model(py::module_& m) {
  using namespace py::literals;
  py::class_<PyJointSpace>(m, "JointSpace", R"doc(A motion-KP joint-space model (tools/train_joint_space.py
--export, models/joint_space.h5) loaded once, its networks kept on the device
between calls. Rows are the model's 15 fps frames: motion the representation's
features [F, 51] (kpe.motion_representation, not normalised), KP classes
-1/0/1 [F, 392] as float, sequence n rows offsets[n] .. offsets[n+1]-1 (None:
one sequence). device: "cpu", "vulkan", "vulkan:N" or "auto".)doc")
      .def(py::init<const std::filesystem::path&, const std::string&, std::optional<int>>(), "path"_a,
           py::kw_only(), "device"_a = "auto", "threads"_a = py::none())
      .def_property_readonly("device", &PyJointSpace::device)
      .def_property_readonly("d_model", &PyJointSpace::d_model)
      .def_property_readonly("skeleton", &PyJointSpace::skeleton, "The training corpus's skeleton.")
      .def("encode", &PyJointSpace::encode, "motion"_a = py::none(), "kp"_a = py::none(), "offsets"_a = py::none(),
           "E_m and / or E_p: {\"z_m\": [N, d], \"z_p\": [N, d]} (the posterior means) of what is given.")
      .def("decode", &PyJointSpace::decode, "lengths"_a, "z_m"_a = py::none(), "z_p"_a = py::none(),
           "output"_a = "motion",
           "D_m (output 'motion': features [sum of lengths, 51]) or D_p ('kp': its values [sum, 392]; class 0 "
           "below 0.5 in magnitude, else the sign) from the memory [z_m], [z_p] or [z_m, z_p].")
      .def("interpolate", &PyJointSpace::interpolate, "motion"_a, "kp"_a, "known"_a, "offsets"_a = py::none(),
           "The paper's interpolation of the rows where known [F] is 0 (docs/joint-space.md): {\"motion\": [F, 51], "
           "known rows exactly as given; \"kp\": the KP it was decoded from [F, 392]}.")
      .def("modify", &PyJointSpace::modify, "motion"_a, "kp"_a, "offsets"_a = py::none(), "edits"_a,
           "edits: (sequence index, phrase id or text, sign +1/-1/0, first, last) in 15 fps rows, inclusive; the "
           "rows of each span masked and the phrase set there, then interpolate. Returns as interpolate.");
}

}  // namespace kpe::python
