#include "host/python/motion_input.h"

#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "engine/base/error.h"
#include "engine/motion/conform_batch.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_checks.h"
#include "host/hdf5/sequence_offsets.h"

namespace kpe::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string out = "[";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) out += (d ? ", " : "") + std::to_string(a.shape(d));
  return out + "]";
}

py::array_t<float, py::array::c_style> joints_array(const py::handle& object, const std::string& context,
                                                    const std::string& name) {
  auto a = as_array<float>(object, context, name);
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw InputError(context + ": " + name + " must have shape [frames, joints, 3], not " + shape_text(a));
  return a;
}

// The arrays of a list, one sequence each, concatenated into one batch.
py::array_t<float, py::array::c_style> concatenated(const py::list& list, const std::string& context,
                                                    std::vector<int64_t>& offsets) {
  std::vector<py::array_t<float, py::array::c_style>> arrays;
  for (size_t n = 0; n < list.size(); ++n) {
    arrays.push_back(joints_array(list[n], context, "joints[" + std::to_string(n) + "]"));
    if (arrays.back().shape(1) != arrays.front().shape(1))
      throw InputError(context + ": joints[" + std::to_string(n) + "] has " + std::to_string(arrays.back().shape(1)) +
                       " joints, joints[0] " + std::to_string(arrays.front().shape(1)));
    offsets.push_back(offsets.back() + arrays.back().shape(0));
  }
  if (arrays.empty()) throw InputError(context + ": joints is an empty list");
  py::array_t<float, py::array::c_style> out({offsets.back(), static_cast<int64_t>(arrays.front().shape(1)), int64_t{3}});
  float* dst = out.mutable_data();
  for (const auto& a : arrays) {
    std::memcpy(dst, a.data(), a.nbytes());
    dst += a.size();
  }
  return out;
}

bool in_kp_form(const MotionInput& input) {
  return input.skeleton->name == "kp17" && input.format.fps == kKpFps && input.format.up == UpAxis::z &&
         input.format.metres_per_unit == 1.0;
}

// Vulkan extractors kept between calls, by device and settings.
struct KeptExtractor {
  std::mutex busy;
  std::unique_ptr<Extractor> extractor;
};

std::string settings_key(const std::string& device, const ExtractSettings& s) {
  std::string key = device + "|" + std::to_string(static_cast<int>(s.profile)) + "|";
  key.append(reinterpret_cast<const char*>(&s.threshold), sizeof s.threshold);
  key.append(s.available.begin(), s.available.end());
  return key;
}

}  // namespace

MotionInput motion_input(const py::handle& joints, const py::handle& offsets, const py::handle& names,
                         const MotionOptions& options, const std::string& context) {
  MotionInput in;
  in.skeleton = &naming_item(context, "skeleton", [&]() -> const Skeleton& { return skeleton_by_name(options.skeleton); });
  check_fps(context, options.fps);
  in.format.fps = options.fps;
  in.format.up = naming_item(context, "up_axis", [&] { return up_axis_from_id(options.up_axis); });
  in.format.metres_per_unit = naming_item(context, "units", [&] { return metres_per_unit(options.units); });
  in.offsets = {0};
  if (py::isinstance<py::list>(joints) || py::isinstance<py::tuple>(joints)) {
    if (!offsets.is_none()) throw InputError(context + ": offsets apply to one [frames, joints, 3] array, not a list");
    in.joints = concatenated(py::list(py::reinterpret_borrow<py::object>(joints)), context, in.offsets);
  } else {
    in.joints = joints_array(joints, context, "joints");
    if (offsets.is_none()) {
      in.offsets.push_back(in.joints.shape(0));
    } else {
      const auto o = as_index_array(offsets, context, "offsets");
      if (o.ndim() != 1) throw InputError(context + ": offsets must have shape [sequences + 1], not " + shape_text(o));
      in.offsets.assign(o.data(), o.data() + o.size());
    }
  }
  check_joint_count(context, *in.skeleton, in.joints.shape(1));
  in.num_joints = static_cast<int>(in.joints.shape(1));
  const int64_t sequences = std::max<int64_t>(0, static_cast<int64_t>(in.offsets.size()) - 1);
  if (names.is_none()) {
    for (int64_t n = 0; n < sequences; ++n) in.names.push_back(std::to_string(n));
  } else {
    for (const py::handle& name : names) in.names.push_back(py::str(name));
  }
  check_sequence_offsets(context, in.offsets, in.names, in.joints.shape(0), "joints", 2);
  in.kp_offsets = {0};
  for (int64_t n = 0; n < sequences; ++n)
    in.kp_offsets.push_back(in.kp_offsets.back() +
                            checked_kp_length(context, in.names[n], in.offsets[n + 1] - in.offsets[n], options.fps));
  return in;
}

namespace {

// phrase_availability walks every phrase's joints (~0.1 ms), most of the
// cost of a call on one short sequence: each skeleton's mask is found once.
const std::vector<uint8_t>& availability(const Skeleton& skeleton, Profile profile) {
  static std::mutex mutex;
  static std::map<std::pair<const Skeleton*, Profile>, std::vector<uint8_t>> masks;
  std::lock_guard lock(mutex);
  auto [it, added] = masks.try_emplace({&skeleton, profile});
  if (added) it->second = phrase_availability(skeleton, Catalog::get(profile));
  return it->second;
}

}  // namespace

ExtractSettings extract_settings(const Skeleton& skeleton, const std::string& profile, std::optional<double> threshold) {
  const Profile p = profile_from_id(profile);
  ExtractSettings settings{p, threshold.value_or(default_threshold(p)), availability(skeleton, p)};
  check_settings(settings);
  return settings;
}

std::string extract_input(const MotionInput& input, const ExtractSettings& settings, const std::string& device,
                   ThreadPool& pool, int8_t* kp, float* indicators, const std::string& context) {
  const auto check = [&](int64_t n, int64_t frame, std::span<const float> values) {
    check_coordinate_frames(context, input.names[n], frame, input.num_joints, input.format.metres_per_unit, values);
  };
  const SourceBatch source{.joints = input.joints.data(), .num_joints = input.num_joints,
                           .offsets = input.offsets, .format = input.format, .fps = {}};
  // KP-form input is extracted where it lies; only its values are checked.
  std::vector<float> conformed;
  const float* kp_joints = input.joints.data();
  if (in_kp_form(input)) {
    pool.parallel_for(input.sequences(), 1, [&](int64_t begin, int64_t end) {
      for (int64_t n = begin; n < end; ++n)
        check(n, 0, {kp_joints + input.offsets[n] * kNumJoints * 3,
                     static_cast<size_t>(input.offsets[n + 1] - input.offsets[n]) * kNumJoints * 3});
    });
  } else {
    conformed.resize(static_cast<size_t>(input.kp_frames()) * kNumJoints * 3);
    conform_batch(*input.skeleton, source, input.kp_offsets, conformed.data(), pool, check);
    kp_joints = conformed.data();
  }
  const MotionView view{kp_joints, input.kp_offsets};
  if (view.frames() == 0) return device;

  // Whether `device` takes the CPU path ("auto" without a GPU) is found
  // once per key, as make_extractor decides it: the entry then holds no
  // extractor and each call builds its own on `pool`.
  static std::mutex kept_mutex;
  static std::map<std::string, std::unique_ptr<KeptExtractor>> kept;
  const std::string key = settings_key(device, settings);
  KeptExtractor* entry = nullptr;
  {
    std::lock_guard lock(kept_mutex);
    if (auto it = kept.find(key); it != kept.end()) entry = it->second.get();
  }
  if (!entry) {
    auto made = std::make_unique<KeptExtractor>();
    made->extractor = make_extractor(device, settings, pool);
    if (made->extractor->device_name() == "cpu") made->extractor.reset();
    std::lock_guard lock(kept_mutex);
    auto& slot = kept[key];
    if (!slot) slot = std::move(made);
    entry = slot.get();
  }
  if (!entry->extractor) {
    make_extractor("cpu", settings, pool)->extract(view, {kp, indicators});
    return "cpu";
  }
  std::lock_guard busy(entry->busy);
  entry->extractor->extract(view, {kp, indicators});
  return entry->extractor->device_name();
}

}  // namespace kpe::python
