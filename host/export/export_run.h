// `kpe export`: every sequence of a motion corpus (or those named) as a file
// of its own in a folder: BVH for Blender and DCC tools, .npy [T, J, 3]
// float32 as T2M-GPT and MoMask write, or JSON for web tools.
//
// Everything that can be wrong with the input (the skeleton, the names as
// paths, the coordinates) or with existing outputs is found before the first
// file is written; each file is written atomically.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/export/export_hierarchy.h"

namespace kpe {

enum class ExportFormat { bvh, npy, json };
ExportFormat export_format_from_id(std::string_view id);  // "bvh", "npy", "json"
// The extension of the files of `format`: ".bvh", ".npy", ".json".
std::string export_extension(ExportFormat format);
// cm for BVH (what MotionBuilder, Maya and most BVH files use), m for npy and
// json (HumanML3D's joints, three.js).
std::string default_export_units(ExportFormat format);

struct ExportRequest {
  std::string input;
  std::string output_dir;
  ExportFormat format = ExportFormat::bvh;
  std::vector<std::string> names;  // empty: every sequence
  RestPose rest = RestPose::first_frame;
  std::string units;               // "m" or "cm"; empty: default_export_units
  UpAxis up = UpAxis::y;
  bool force = false;
  bool quiet = false;
};

struct ExportSummary {
  int64_t files = 0;
  int64_t frames = 0;
};

ExportSummary run_export(const ExportRequest& request);

// Positions of a stored sequence ([frames, J, 3] in the corpus's `format`)
// in the export's axes and units, in place: metres and z up as everywhere in
// kpe, then y up by the inverse of what kpe import does to y-up sources.
void to_export_axes(std::vector<float>& joints, const SourceFormat& format, UpAxis up, double metres_per_unit);

}  // namespace kpe
