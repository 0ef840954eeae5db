#include "host/export/export_run.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "engine/base/closest_names.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/export/bvh_export.h"
#include "engine/export/bvh_writer.h"
#include "engine/io/npy_writer.h"
#include "host/export/export_paths.h"
#include "host/export/motion_json.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_file.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace fs = std::filesystem;

ExportFormat export_format_from_id(std::string_view id) {
  if (id == "bvh") return ExportFormat::bvh;
  if (id == "npy") return ExportFormat::npy;
  if (id == "json") return ExportFormat::json;
  throw Error("unknown export format " + shown_text(id) + " (expected bvh, npy or json)");
}

std::string export_extension(ExportFormat format) {
  switch (format) {
    case ExportFormat::bvh: return ".bvh";
    case ExportFormat::npy: return ".npy";
    case ExportFormat::json: return ".json";
  }
  return "";
}

std::string default_export_units(ExportFormat format) { return format == ExportFormat::bvh ? "cm" : "m"; }

void to_export_axes(std::vector<float>& joints, const SourceFormat& format, UpAxis up, double metres_per_unit) {
  to_metres_z_up(joints, format);
  const float scale = static_cast<float>(1.0 / metres_per_unit);
  for (size_t i = 0; i + 3 <= joints.size(); i += 3) {
    const float x = joints[i], y = joints[i + 1], z = joints[i + 2];
    joints[i] = x * scale;
    joints[i + 1] = (up == UpAxis::y ? z : y) * scale;
    joints[i + 2] = (up == UpAxis::y ? -y : z) * scale;
  }
}

namespace {

std::vector<int64_t> selected_sequences(const ExportRequest& r, const std::vector<std::string>& names) {
  std::vector<int64_t> out;
  if (r.names.empty()) {
    for (int64_t n = 0; n < static_cast<int64_t>(names.size()); ++n) out.push_back(n);
    return out;
  }
  for (const std::string& name : r.names) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError(no_such_sequence(r.input, names, name));
    const int64_t n = it - names.begin();
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  return out;
}

const KinematicTree& tree_of(const CorpusReader& reader) {
  try {
    return kinematic_tree(reader.skeleton(), reader.num_joints());
  } catch (const Error& e) {
    throw InputError(reader.path() + ": " + e.what());
  }
}

// KP form writes the joints its source lacked as rows of 0 (the eyes of
// kp15 input in the output of reconstruct, interpolate and modify,
// engine/joint/motion_representation.h): a kp17 sequence whose eyes are 0
// in every frame is kp15, exported without them rather than with two bones
// to the origin.
const KinematicTree& tree_of_sequence(const KinematicTree& tree, std::vector<float>& joints) {
  if (tree.skeleton != "kp17") return tree;
  const size_t J = kNumJoints, eyes = index(Joint::left_eye);
  for (size_t i = 0; i < joints.size(); i += 3 * J)
    for (size_t k = 3 * eyes; k < 3 * J; ++k)
      if (joints[i + k] != 0.0f) return tree;
  std::vector<float> kept;
  kept.reserve(joints.size() / J * eyes);
  for (size_t i = 0; i < joints.size(); i += 3 * J) kept.insert(kept.end(), &joints[i], &joints[i] + 3 * eyes);
  joints = std::move(kept);
  return kinematic_tree(skeleton_by_name("kp15"), static_cast<int>(eyes));
}

std::string file_bytes(const ExportRequest& r, const KinematicTree& tree, const std::string& name,
                       const std::vector<float>& joints, int64_t frames, double fps, const std::string& units) {
  switch (r.format) {
    case ExportFormat::bvh:
      return bvh_text(export_bvh(tree, joints.data(), frames, fps, r.rest, r.up));
    case ExportFormat::npy: {
      const int64_t shape[3] = {frames, tree.size(), 3};
      return npy_float32_bytes(shape, joints);
    }
    case ExportFormat::json:
      return motion_json({name, units, r.up == UpAxis::y ? "y" : "z", fps}, tree, joints.data(), frames);
  }
  return "";
}

}  // namespace

ExportSummary run_export(const ExportRequest& r) {
  const std::string units = r.units.empty() ? default_export_units(r.format) : r.units;
  if (units != "m" && units != "cm") throw Error("--units: m or cm, not " + shown_text(units));
  const double metres = metres_per_unit(units);
  const CorpusReader reader = CorpusReader::open(r.input);
  const KinematicTree& tree = tree_of(reader);
  const std::vector<std::string>& names = reader.names();
  const std::vector<int64_t> chosen = selected_sequences(r, names);
  const fs::path dir(r.output_dir);
  std::vector<fs::path> paths;
  std::set<fs::path> seen;
  for (int64_t n : chosen) {
    paths.push_back(export_path(r.input, dir, names[n], export_extension(r.format)));
    if (!seen.insert(paths.back()).second)
      throw InputError(r.input + ": sequence " + shown_text(names[n]) +
                       ": named twice in the corpus (both would be written to one file)");
    check_output_name(paths.back().string());
    if (!r.force && fs::exists(fs::symlink_status(paths.back())))
      throw OutputError(paths.back().string() + ": output exists (use --force to overwrite)");
  }
  // Coordinates are checked in a pass of their own, so that a bad sequence
  // late in the corpus leaves no files of the earlier ones behind.
  int64_t total_frames = 0;
  for (int64_t n : chosen) {
    reader.read_source(n);
    total_frames += reader.source_offsets()[n + 1] - reader.source_offsets()[n];
  }
  Progress progress("export", total_frames, r.quiet, "frames");
  ExportSummary summary;
  for (size_t k = 0; k < chosen.size(); ++k) {
    const int64_t n = chosen[k];
    std::vector<float> joints = reader.read_source(n);
    const SourceFormat format = reader.sequence_format(n);
    const KinematicTree& present = tree_of_sequence(tree, joints);
    const int64_t frames = static_cast<int64_t>(joints.size()) / (3 * present.size());
    to_export_axes(joints, format, r.up, metres);
    const std::string bytes = file_bytes(r, present, names[n], joints, frames, format.fps, units);
    make_export_folders(dir, paths[k]);
    write_text_output(paths[k].string(), bytes, r.force);
    ++summary.files;
    summary.frames += frames;
    progress.advance(frames);
  }
  progress.finish();
  return summary;
}

}  // namespace kpe
