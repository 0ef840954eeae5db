// The checks a corpus passes, shared by CorpusReader (on open and read) and
// CorpusWriter (on open and append), so that whatever the writer accepts the
// reader opens. Every error is an InputError naming the file, the item and
// the problem: for an importer the corpus content is its input.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "engine/base/error.h"
#include "engine/motion/skeleton.h"

namespace kpe {

// Runs `f`, prefixing the message of an engine error with the file and item
// and making it an InputError.
template <class F>
decltype(auto) naming_item(const std::string& context, const std::string& item, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    throw InputError(context + ": " + item + ": " + e.what());
  }
}

// The root attribute 'fps'.
void check_fps(const std::string& context, double fps);
// One entry of '/fps': "CONTEXT: dataset '/fps': sequence 'NAME': ...".
void check_sequence_fps(const std::string& context, const std::string& name, double fps);
void check_joint_count(const std::string& context, const Skeleton& skeleton, int64_t joints);
// A per-sequence dataset ('/texts', '/fps') has one entry per name.
void check_entry_count(const std::string& context, const std::string& dataset, size_t entries,
                       size_t names);

// The lowest rate a sequence may have: resampling to 30 fps makes at most
// 30 frames of each source frame, so a tiny file cannot declare an absurdly
// long sequence (2 frames at 1e-5 fps would make 3 million).
inline constexpr double kMinSourceFps = 1.0;

// Frames of a sequence of `frames` source frames at `fps` once resampled to
// 30 fps; refuses fewer than 2 (Kinematic Phrases need 2) and rates below
// kMinSourceFps.
int64_t checked_kp_length(const std::string& context, const std::string& name, int64_t frames,
                          double fps);

// The largest coordinate magnitude kpe accepts, in metres (after unit
// conversion): 10 km. Motion capture and generated motion stay within metres
// to a few hundred metres of travel; the bound keeps every product the
// extractors form in float32 (squared distances, cross and dot products of
// coordinate differences, up to fourth powers: (2e4)^4 = 1.6e17) far from
// float32's 3.4e38, so the CPU and the Vulkan devices cannot overflow into
// different infinities, and float32 still resolves 1 mm at the bound.
constexpr double kMaxCoordinateMetres = 1e4;

// Index of the first coordinate that is NaN, infinite, or beyond
// kMaxCoordinateMetres in magnitude once multiplied by `metres_per_unit`;
// values.size() when all are fine.
size_t first_bad_coordinate(std::span<const float> values, double metres_per_unit);
// What is wrong with such a coordinate: "non-finite coordinate", or
// "coordinate 3e+38 (3e+38 m) is beyond the 10 km kpe accepts".
std::string bad_coordinate_problem(float value, double metres_per_unit);
// "CONTEXT: sequence 'NAME' frame F joint J: PROBLEM".
[[noreturn]] void throw_bad_coordinate(const std::string& context, const std::string& name,
                                       int64_t frame, int64_t joint, float value,
                                       double metres_per_unit);
// throw_bad_coordinate for the first bad value of `values`, frames of
// `num_joints` joints starting at frame `first_frame` of sequence `name`.
void check_coordinate_frames(const std::string& context, const std::string& name, int64_t first_frame,
                             int num_joints, double metres_per_unit, std::span<const float> values);

}  // namespace kpe
