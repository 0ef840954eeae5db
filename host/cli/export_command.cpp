// kpe export: a corpus's sequences as BVH (a hierarchy of the skeleton with
// rotations solved from the positions), .npy joint arrays or JSON, one file
// per sequence in a folder.
#include <cstdio>
#include <memory>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/export/export_run.h"

namespace kpe::cli {
namespace {

struct ExportOptions {
  ExportRequest request;
  std::string format = "bvh", rest = "first-frame", up = "y";
};

}  // namespace

void add_export_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export", "Write a corpus's sequences as BVH (Blender, DCC tools), .npy [T, J, 3] or JSON, a file each");
  sub->add_option("input", o->request.input, "motion corpus .h5 (imported, decoded, reconstructed, ...)")
      ->check(input_file())
      ->required();
  sub->add_option("-o,--output", o->request.output_dir,
                  "folder to write NAME.bvh|npy|json into (made if missing; a name's slashes make subfolders)")
      ->check(output_path())
      ->required();
  sub->add_option("--format", o->format, "bvh (default), npy or json")->check(CLI::IsMember({"bvh", "npy", "json"}));
  sub->add_option("--name", o->request.names, "a sequence to export (repeatable; default: every sequence)");
  CLI::Option* rest = sub->add_option("--skeleton-from", o->rest,
                  "BVH rest pose: first-frame (default: each bone's direction in frame 0) or tpose")
      ->check(CLI::IsMember({"first-frame", "tpose"}));
  sub->add_option("--units", o->request.units, "m or cm (default: cm for bvh, m for npy and json)")
      ->check(CLI::IsMember({"m", "cm"}));
  sub->add_option("--up-axis", o->up, "y (default, BVH's and HumanML3D's convention) or z")
      ->check(CLI::IsMember({"y", "z"}));
  sub->add_flag("-f,--force", o->request.force, "overwrite existing files");
  sub->add_flag("-q,--quiet", o->request.quiet, "no progress bar");
  sub->callback([o, rest] {
    ExportRequest& r = o->request;
    r.format = export_format_from_id(o->format);
    // A rest pose belongs to a hierarchy: npy and json hold positions only.
    if (rest->count() > 0 && r.format != ExportFormat::bvh)
      throw Error("--skeleton-from applies to --format bvh only (npy and json hold the positions as they are)");
    r.rest = rest_pose_from_id(o->rest);
    r.up = up_axis_from_id(o->up);
    const ExportSummary s = run_export(r);
    std::printf("%s: %lld files, %lld frames (%s, %s, %s up)\n", one_line(r.output_dir).c_str(),
                static_cast<long long>(s.files), static_cast<long long>(s.frames), o->format.c_str(),
                (r.units.empty() ? default_export_units(r.format) : r.units).c_str(), o->up.c_str());
  });
}

}  // namespace kpe::cli
