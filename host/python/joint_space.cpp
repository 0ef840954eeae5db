// kpe.conform, kpe.motion_representation, kpe.joints_from_representation:
// KP-form joints of any motion, and the joint space's motion representation
// (engine/joint/motion_representation.h) of them and back, on NumPy arrays.
#include <cstring>

#include "engine/base/error.h"
#include "engine/joint/motion_representation.h"
#include "engine/motion/corpus_checks.h"
#include "host/hdf5/sequence_offsets.h"
#include "host/python/bindings.h"
#include "host/python/motion_input.h"

namespace kpe::python {
namespace {

constexpr const char* kConform = "kpe.conform";
constexpr const char* kRepresentation = "kpe.motion_representation";
constexpr const char* kJoints = "kpe.joints_from_representation";

py::array_t<int64_t> int64_vector(const std::vector<int64_t>& v) {
  return py::array_t<int64_t>(static_cast<py::ssize_t>(v.size()), v.data());
}

joint::PresentJoints present_joints(const std::string& skeleton, const std::string& context) {
  const Skeleton& s = naming_item(context, "skeleton", [&]() -> const Skeleton& { return skeleton_by_name(skeleton); });
  joint::PresentJoints present{};
  for (int j = 0; j < kNumJoints; ++j) present[j] = s.has(static_cast<Joint>(j));
  return present;
}

std::vector<int64_t> offsets_of(const py::object& offsets, int64_t frames, const std::string& context) {
  if (offsets.is_none()) return {0, frames};
  const auto o = as_index_array(offsets, context, "offsets");
  if (o.ndim() != 1) throw InputError(context + ": offsets must have shape [sequences + 1]");
  return {o.data(), o.data() + o.size()};
}

std::vector<std::string> names_of(const py::object& names, size_t sequences) {
  std::vector<std::string> out;
  if (names.is_none())
    for (size_t n = 0; n < sequences; ++n) out.push_back(std::to_string(n));
  else
    for (const py::handle& name : names) out.push_back(py::str(name));
  return out;
}

py::dict conform(const py::object& joints, const std::optional<std::string>& skeleton, const py::object& fps,
                 const std::string& up_axis, const std::string& units, const py::object& offsets,
                 const py::object& lengths, const py::object& names, std::optional<int> threads) {
  const MotionInput input = motion_input(joints, offsets, lengths, names, {skeleton.value_or(""), fps, up_axis, units}, kConform);
  std::optional<ThreadPool> own_pool;
  ThreadPool& pool = pool_for(threads, own_pool, kConform);
  py::array_t<float> out({input.kp_frames(), int64_t{kNumJoints}, int64_t{3}});
  float* dst = out.mutable_data();
  {
    py::gil_scoped_release release;
    conform_input(input, pool, dst, kConform);
  }
  py::dict d;
  d["joints"] = out;
  d["offsets"] = int64_vector(input.kp_offsets);
  d["skeleton"] = input.skeleton->name;
  return d;
}

py::dict motion_representation(const py::object& joints_object, const py::object& offsets_object,
                               const std::string& skeleton, const py::object& names_object) {
  const joint::PresentJoints present = present_joints(skeleton, kRepresentation);
  const auto joints = as_array<float>(joints_object, kRepresentation, "joints");
  if (joints.ndim() != 3 || joints.shape(1) != kNumJoints || joints.shape(2) != 3)
    throw InputError(std::string(kRepresentation) + ": joints must be KP-form [frames, 17, 3] (kpe.conform gives them)");
  const std::vector<int64_t> offsets = offsets_of(offsets_object, joints.shape(0), kRepresentation);
  const std::vector<std::string> names = names_of(names_object, offsets.empty() ? 0 : offsets.size() - 1);
  check_sequence_offsets(kRepresentation, offsets, names, joints.shape(0), "joints", 1);
  joint::Representation r;
  {
    py::gil_scoped_release release;
    const float* data = joints.data();
    for (size_t n = 0; n + 1 < offsets.size(); ++n)
      check_coordinate_frames(kRepresentation, names[n], 0, kNumJoints, 1.0,
                              {data + offsets[n] * kNumJoints * 3, static_cast<size_t>(offsets[n + 1] - offsets[n]) * kNumJoints * 3});
    r = joint::motion_representation({data, static_cast<size_t>(joints.size())}, offsets, present, kRepresentation);
  }
  const auto sequences = static_cast<py::ssize_t>(r.canonicalisations.size());
  py::array_t<float> features({r.offsets.back(), int64_t{joint::kFeatureDim}});
  std::memcpy(features.mutable_data(), r.features.data(), r.features.size() * sizeof(float));
  py::array_t<double> rotation(sequences);
  py::array_t<double> translation({sequences, py::ssize_t{3}});
  for (py::ssize_t n = 0; n < sequences; ++n) {
    rotation.mutable_at(n) = r.canonicalisations[n].rotation;
    for (int k = 0; k < 3; ++k) translation.mutable_at(n, k) = r.canonicalisations[n].translation[k];
  }
  py::dict d;
  d["features"] = features;
  d["offsets"] = int64_vector(r.offsets);
  d["rotation"] = rotation;
  d["translation"] = translation;
  return d;
}

py::array_t<float> joints_from_representation(const py::object& features_object, const py::object& offsets_object,
                                              const py::object& rotation_object, const py::object& translation_object,
                                              const std::string& skeleton) {
  const joint::PresentJoints present = present_joints(skeleton, kJoints);
  const auto features = as_array<float>(features_object, kJoints, "features");
  if (features.ndim() != 2 || features.shape(1) != joint::kFeatureDim)
    throw InputError(std::string(kJoints) + ": features must be [frames, " + std::to_string(joint::kFeatureDim) + "]");
  const std::vector<int64_t> offsets = offsets_of(offsets_object, features.shape(0), kJoints);
  const size_t sequences = offsets.empty() ? 0 : offsets.size() - 1;
  check_sequence_offsets(kJoints, offsets, names_of(py::none(), sequences), features.shape(0), "features", 1);
  const size_t bad = first_bad_coordinate({features.data(), static_cast<size_t>(features.size())}, 1.0);
  if (bad < static_cast<size_t>(features.size()))
    throw InputError(std::string(kJoints) + ": features frame " + std::to_string(bad / joint::kFeatureDim) + " column " +
                     std::to_string(bad % joint::kFeatureDim) + ": " + bad_coordinate_problem(features.data()[bad], 1.0));
  const auto rotation = as_array<double>(rotation_object, kJoints, "rotation");
  const auto translation = as_array<double>(translation_object, kJoints, "translation");
  if (rotation.ndim() != 1 || static_cast<size_t>(rotation.shape(0)) != sequences)
    throw InputError(std::string(kJoints) + ": rotation must be [" + std::to_string(sequences) + "], one per sequence");
  if (translation.ndim() != 2 || static_cast<size_t>(translation.shape(0)) != sequences || translation.shape(1) != 3)
    throw InputError(std::string(kJoints) + ": translation must be [" + std::to_string(sequences) + ", 3], one per sequence");
  std::vector<joint::Canonicalisation> canonicalisations(sequences);
  for (size_t n = 0; n < sequences; ++n) {
    canonicalisations[n].rotation = rotation.at(n);
    for (int k = 0; k < 3; ++k) canonicalisations[n].translation[k] = translation.at(n, k);
  }
  std::vector<float> joints;
  {
    py::gil_scoped_release release;
    joints = joint::joints_from_representation({features.data(), static_cast<size_t>(features.size())}, offsets,
                                               canonicalisations, present, kJoints);
  }
  py::array_t<float> out({offsets.back(), int64_t{kNumJoints}, int64_t{3}});
  std::memcpy(out.mutable_data(), joints.data(), joints.size() * sizeof(float));
  return out;
}

}  // namespace

void bind_joint_space(py::module_& m) {
  using namespace py::literals;
  m.def("conform", &conform, "joints"_a, py::kw_only(), "skeleton"_a = py::none(), "fps"_a = 30.0, "up_axis"_a = "z",
        "units"_a = "m", "offsets"_a = py::none(), "lengths"_a = py::none(), "names"_a = py::none(),
        "threads"_a = py::none(),
        R"doc(Motion in KP form, as `kpe extract` conforms it before extracting.

joints, skeleton, fps, up_axis, units, offsets, lengths, threads: as for
kpe.extract (one sequence, a ragged batch with offsets, a list, a padded
batch with lengths; each sequence from its own rate); names: N strings
for error lines.

Returns {"joints": float32 [F30, 17, 3] (kp17 order, metres, z up, 30 fps;
joints the skeleton lacks are 0), "offsets": int64 [N + 1] at 30 fps,
"skeleton": the skeleton's name (for kpe.motion_representation)}.)doc");
  m.def("motion_representation", &motion_representation, "joints"_a, "offsets"_a = py::none(), py::kw_only(),
        "skeleton"_a = "kp17", "names"_a = py::none(),
        R"doc(The joint space's motion representation of KP-form clips.

joints: float32 [F30, 17, 3] at 30 fps (kpe.conform's), offsets [N + 1]
(None: one clip); skeleton: the source skeleton (joints it lacks are not
read: their features are 0); names: N strings for error lines.
Each clip is taken at 15 fps (its even frames) and canonicalised from its
first frame: the pelvis moved to the origin in x and y, then rotated about
z so that the hips' facing (the shoulders' where the hips coincide) is +y.

Returns {"features": float32 [F15, 51] (per frame, canonical: the pelvis,
then the 16 other joints minus the pelvis, kp17 order), "offsets": int64
[N + 1] at 15 fps, "rotation": float64 [N] (radians about +z),
"translation": float64 [N, 3] (z 0)}: canonical = Rz(rotation) (world -
translation).)doc");
  m.def("joints_from_representation", &joints_from_representation, "features"_a, "offsets"_a, "rotation"_a,
        "translation"_a, py::kw_only(), "skeleton"_a = "kp17",
        R"doc(World joints float32 [F15, 17, 3] of kpe.motion_representation's
features [F15, 51] with its offsets, rotation [N] and translation [N, 3]
(world = Rz(-rotation) canonical + translation); joints the skeleton lacks
are 0.)doc");
}

}  // namespace kpe::python
