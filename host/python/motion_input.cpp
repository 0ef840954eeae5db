#include "host/python/motion_input.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "engine/base/error.h"
#include "engine/base/number_text.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/conform_batch.h"
#include "engine/motion/corpus_checks.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/sequence_offsets.h"

namespace kpe::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string out = "[";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) out += (d ? ", " : "") + std::to_string(a.shape(d));
  return out + "]";
}

void check_joints_shape(const py::array& a, const std::string& context, const std::string& name) {
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw InputError(context + ": " + name + " must have shape [frames, joints, 3], not " + shape_text(a));
}

// Sequences held in arrays of their own (a list's, a padded batch's rows)
// concatenated into one batch. Its size is checked before it is made, and
// each array is converted (when it must be) only while it is copied in.
py::array_t<float, py::array::c_style> concatenated(const std::vector<py::object>& items, const std::string& context,
                                                    std::vector<int64_t>& offsets) {
  if (items.empty()) throw InputError(context + ": joints is an empty list");
  const auto name = [](size_t n) { return "joints[" + std::to_string(n) + "]"; };
  std::vector<py::array> arrays;
  for (size_t n = 0; n < items.size(); ++n) {
    const py::array a = py::array::ensure(items[n]);
    if (!a) throw_not_an_array(context, name(n), py::dtype::of<float>());
    check_joints_shape(a, context, name(n));
    if (!arrays.empty() && a.shape(1) != arrays.front().shape(1))
      throw InputError(context + ": " + name(n) + " has " + std::to_string(a.shape(1)) + " joints, joints[0] " +
                       std::to_string(arrays.front().shape(1)));
    offsets.push_back(offsets.back() + a.shape(0));
    arrays.push_back(a);
  }
  auto out = new_float_array({offsets.back(), arrays.front().shape(1), 3}, context, "joints");
  float* dst = out.mutable_data();
  for (size_t n = 0; n < arrays.size(); ++n) {
    const auto a = as_array<float>(arrays[n], context, name(n));
    std::memcpy(dst, a.data(), a.nbytes());
    dst += a.size();
  }
  return out;
}

// A padded batch [B, T, J, 3] whose sequence b is its first lengths[b]
// frames: as it lies when no sequence is padded, else its sequences
// concatenated.
py::array_t<float, py::array::c_style> padded_batch(const py::handle& joints, const py::handle& lengths,
                                                    const std::string& context, std::vector<int64_t>& offsets) {
  const py::array padded = py::array::ensure(joints);
  if (!padded) throw_not_an_array(context, "joints", py::dtype::of<float>());
  if (padded.ndim() != 4 || padded.shape(3) != 3)
    throw InputError(context + ": joints with lengths must have shape [batch, frames, joints, 3], not " +
                     shape_text(padded));
  const auto l = as_index_array(lengths, context, "lengths");
  const int64_t batch = padded.shape(0), frames = padded.shape(1);
  if (l.ndim() != 1 || l.shape(0) != batch)
    throw InputError(context + ": lengths must have shape [" + std::to_string(batch) + "], one per sequence of joints " +
                     shape_text(padded) + ", not " + shape_text(l));
  bool padding = false;
  for (int64_t b = 0; b < batch; ++b) {
    if (l.at(b) < 1 || l.at(b) > frames)
      throw InputError(context + ": lengths[" + std::to_string(b) + "] is " + std::to_string(l.at(b)) +
                       ", not 1 to the " + std::to_string(frames) + " frames of the padded batch");
    padding = padding || l.at(b) < frames;
  }
  if (padding) {
    std::vector<py::object> rows;
    for (int64_t b = 0; b < batch; ++b) rows.push_back(padded[py::make_tuple(b, py::slice(0, l.at(b), 1))]);
    return concatenated(rows, context, offsets);
  }
  for (int64_t b = 0; b < batch; ++b) offsets.push_back(offsets.back() + frames);
  const auto whole = as_array<float>(padded, context, "joints");
  return py::array_t<float, py::array::c_style>({batch * frames, static_cast<int64_t>(padded.shape(2)), int64_t{3}},
                                                whole.data(), whole);
}

// `fps` as a number (every sequence's rate) or one number per sequence:
// `each` empty for a number.
struct Rates {
  double common = kKpFps;
  std::vector<double> each;
};

Rates rates_of(const py::handle& fps, const std::string& context) {
  const py::array a = py::array::ensure(fps);
  const char kind = a ? a.dtype().kind() : '\0';
  if (!a || (kind != 'f' && kind != 'i' && kind != 'u') || a.ndim() > 1)
    throw InputError(context + ": fps must be a number or a sequence of numbers, one per sequence");
  const auto values = as_array<double>(a, context, "fps");
  for (py::ssize_t n = 0; n < values.size(); ++n)
    if (!(std::isfinite(values.data()[n]) && values.data()[n] > 0.0))
      throw InputError(context + ": fps" + (a.ndim() ? "[" + std::to_string(n) + "]" : std::string()) +
                       " must be a positive number, not " + number_text(values.data()[n]));
  Rates r;
  if (a.ndim() == 0) r.common = values.data()[0];
  else r.each.assign(values.data(), values.data() + values.size());
  return r;
}

bool in_kp_form(const MotionInput& input) {
  return input.skeleton->name == "kp17" && input.fps.empty() && input.format.fps == kKpFps && input.format.up == UpAxis::z &&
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

MotionInput motion_input(const py::handle& joints, const py::handle& offsets, const py::handle& lengths,
                         const py::handle& names, const MotionOptions& options, const std::string& context) {
  MotionInput in;
  if (!options.skeleton.empty())
    in.skeleton = &naming_item(context, "skeleton", [&]() -> const Skeleton& { return skeleton_by_name(options.skeleton); });
  const Rates rates = rates_of(options.fps, context);
  in.format.fps = rates.each.empty() ? rates.common : rates.each.front();
  in.format.up = naming_item(context, "up_axis", [&] { return up_axis_from_id(options.up_axis); });
  in.format.metres_per_unit = naming_item(context, "units", [&] { return metres_per_unit(options.units); });
  in.offsets = {0};
  const bool list = py::isinstance<py::list>(joints) || py::isinstance<py::tuple>(joints);
  if (!lengths.is_none()) {
    if (!offsets.is_none()) throw InputError(context + ": offsets or lengths, not both");
    if (list) throw InputError(context + ": lengths apply to one [batch, frames, joints, 3] array, not a list");
    in.joints = padded_batch(joints, lengths, context, in.offsets);
  } else if (list) {
    if (!offsets.is_none()) throw InputError(context + ": offsets apply to one [frames, joints, 3] array, not a list");
    std::vector<py::object> items;
    for (const py::handle& item : joints) items.push_back(py::reinterpret_borrow<py::object>(item));
    in.joints = concatenated(items, context, in.offsets);
  } else {
    in.joints = as_array<float>(joints, context, "joints");
    if (in.joints.ndim() == 4 && in.joints.shape(3) == 3)
      throw InputError(context + ": joints " + shape_text(in.joints) +
                       " is a padded batch: lengths must give each sequence's frames");
    check_joints_shape(in.joints, context, "joints");
    if (offsets.is_none()) {
      in.offsets.push_back(in.joints.shape(0));
    } else {
      const auto o = as_index_array(offsets, context, "offsets");
      if (o.ndim() != 1) throw InputError(context + ": offsets must have shape [sequences + 1], not " + shape_text(o));
      in.offsets.assign(o.data(), o.data() + o.size());
    }
  }
  if (!in.skeleton) {
    in.skeleton = skeleton_of_joint_count(in.joints.shape(1));
    if (!in.skeleton)
      throw InputError(context + ": no skeleton has " + std::to_string(in.joints.shape(1)) +
                       " joints (skeleton= names one)");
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
  if (!rates.each.empty()) {
    if (static_cast<int64_t>(rates.each.size()) != sequences)
      throw InputError(context + ": fps has " + std::to_string(rates.each.size()) + " rates for " +
                       std::to_string(sequences) + " sequences (one number, or one per sequence)");
    // One rate for all is a number: such input may be in KP form.
    if (std::any_of(rates.each.begin(), rates.each.end(), [&](double r) { return r != rates.each.front(); }))
      in.fps = rates.each;
  }
  in.kp_offsets = {0};
  for (int64_t n = 0; n < sequences; ++n)
    in.kp_offsets.push_back(in.kp_offsets.back() + checked_kp_length(context, in.names[n], in.offsets[n + 1] - in.offsets[n],
                                                                     in.fps.empty() ? in.format.fps : in.fps[n]));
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

void conform_input(const MotionInput& input, ThreadPool& pool, float* out, const std::string& context) {
  const auto check = [&](int64_t n, int64_t frame, std::span<const float> values) {
    check_coordinate_frames(context, input.names[n], frame, input.num_joints, input.format.metres_per_unit, values);
  };
  const SourceBatch source{.joints = input.joints.data(), .num_joints = input.num_joints,
                           .offsets = input.offsets, .format = input.format, .fps = input.fps};
  conform_batch(*input.skeleton, source, input.kp_offsets, out, pool, check);
}

std::string extract_input(const MotionInput& input, const ExtractSettings& settings, const std::string& device,
                   ThreadPool& pool, int8_t* kp, float* indicators, const std::string& context,
                   const std::function<void(const MotionView&)>& kp_form) {
  // KP-form input is extracted where it lies; only its values are checked.
  std::vector<float> conformed;
  const float* kp_joints = input.joints.data();
  if (in_kp_form(input)) {
    pool.parallel_for(input.sequences(), 1, [&](int64_t begin, int64_t end) {
      for (int64_t n = begin; n < end; ++n)
        check_coordinate_frames(context, input.names[n], 0, input.num_joints, input.format.metres_per_unit,
                                {kp_joints + input.offsets[n] * kNumJoints * 3,
                                 static_cast<size_t>(input.offsets[n + 1] - input.offsets[n]) * kNumJoints * 3});
    });
  } else {
    conformed.resize(static_cast<size_t>(input.kp_frames()) * kNumJoints * 3);
    conform_input(input, pool, conformed.data(), context);
    kp_joints = conformed.data();
  }
  const MotionView view{kp_joints, input.kp_offsets};
  if (kp_form) kp_form(view);
  if (view.frames() == 0) return device;

  // Whether `device` takes the CPU path ("auto" without a GPU) is found
  // once per key, as make_extractor decides it: the entry then holds no
  // extractor and each call builds its own on `pool`.
  // Never destroyed, like the module's pool: the map is built before the
  // first extractor loads the Vulkan driver and layers, so at exit its
  // destructor would run after theirs and destroy command buffers inside
  // libraries already torn down (a crash under the validation layer). The
  // process's end releases the devices.
  static std::mutex kept_mutex;
  static auto& kept = *new std::map<std::string, std::unique_ptr<KeptExtractor>>;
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
