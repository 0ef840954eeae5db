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

// Frames of a sequence of `frames` source frames at `fps` once resampled to
// 30 fps; refuses fewer than 2 (Kinematic Phrases need 2).
int64_t checked_kp_length(const std::string& context, const std::string& name, int64_t frames,
                          double fps);

// Index of the first NaN or infinity, or values.size().
size_t first_non_finite(std::span<const float> values);
// InputError "CONTEXT: sequence 'NAME' frame K joint J: non-finite
// coordinate" for the first bad value of `values`, frames of `num_joints`
// joints starting at frame `first_frame` of the sequence.
void check_finite_frames(const std::string& context, const std::string& name, int64_t first_frame,
                         int num_joints, std::span<const float> values);

}  // namespace kpe
