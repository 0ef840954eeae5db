// kpe import: motion files of many formats -> one motion corpus.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "engine/base/shown_text.h"
#include "engine/motion/conform.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/import/import_run.h"

namespace kpe::cli {
namespace {

// Notes and the reasons files were skipped name input files and quote their
// content: each goes through one_line like every other error line.
void print_import_report(const ImportRequest& r, const ImportSummary& s) {
  if (s.partial_left) std::fprintf(stderr, "kpe import: note: %s\n", one_line(*s.partial_left).c_str());
  if (s.resumed_files > 0)
    std::fprintf(stderr, "kpe import: resumed after %lld files done\n", static_cast<long long>(s.resumed_files));
  for (const std::string& note : s.notes) std::fprintf(stderr, "kpe import: note: %s\n", one_line(note).c_str());
  for (const ImportFailure& f : s.failures)
    std::fprintf(stderr, "kpe import: skipped %s\n", one_line(f.reason).c_str());
  const double seconds = std::max(s.seconds, 1e-9);
  std::printf("%s: %lld files, %lld sequences, %lld frames (%s) in %.2f s (%.1f files/s, %.2f M frames/s)",
              r.output.c_str(), static_cast<long long>(s.files), static_cast<long long>(s.sequences),
              static_cast<long long>(s.frames), s.skeleton.c_str(), s.seconds, s.files / seconds,
              s.frames / seconds / 1e6);
  if (!s.failures.empty()) std::printf(", %zu files skipped (see /import_errors)", s.failures.size());
  std::printf("\n");
}

}  // namespace

void add_import_command(CLI::App& app) {
  auto request = std::make_shared<ImportRequest>();
  auto format = std::make_shared<std::string>("auto");
  auto up_axis = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>();
  auto scale = std::make_shared<double>(0.0);
  auto fps = std::make_shared<double>(0.0);
  auto no_sanity = std::make_shared<bool>(false);
  ImportOptions& o = request->options;
  CLI::App* sub = app.add_subcommand("import", "Import motion files (BVH, HumanML3D, AMASS/SMPL-X, MDM, .npy) into a motion corpus (HDF5)");
  sub->add_option("sources", request->sources, "motion files and folders (walked recursively, in sorted order)")
      ->required()->check(input_file_or_folder());
  sub->add_option("-o,--output", request->output, "motion corpus .h5 to write")->check(output_path())->required();
  sub->add_option("--format", *format,
                  "auto (default: from extension, folder and header), bvh, humanml3d (new_joints [T,22,3]), "
                  "humanml3d-vecs (new_joint_vecs [T,263]), amass (SMPL-family .npz, Motion-X [T,322] .npy), "
                  "mdm (MDM results.npy), npy (joints [T,J,3] or [1,T,J,3] .npy, .npz members)")
      ->check(CLI::IsMember({"auto", "bvh", "humanml3d", "humanml3d-vecs", "amass", "mdm", "npy"}));
  sub->add_option("--skeleton", o.skeleton, "skeleton of generic arrays: kp17, kp15, smpl, smplh, smplx, humanml3d (default: from the joint count)");
  sub->add_option("--map", o.map_file, "BVH joint map file (lines 'kp_joint = SourceJoint') for skeletons without a built-in naming")
      ->check(input_file());
  sub->add_option("--body-model", o.body_model, "SMPL, SMPL+H or SMPL-X model .npz for AMASS/SMPL-X/Motion-X parameters")
      ->check(input_file());
  sub->add_option("--texts", request->texts,
                  "captions: a folder of NAME.txt (HumanML3D texts/, first caption kept) or a file of NAME<TAB>caption "
                  "lines (default: a .txt beside each motion file)")
      ->check(input_file_or_folder());
  sub->add_option("--fps", *fps, "source frame rate, overriding the file's (BVH Frame Time; 20 for HumanML3D, 30 for arrays)")
      ->check(positive());
  sub->add_option("--up-axis", *up_axis, "source up axis y or z, overriding the format's (y for BVH and HumanML3D)")
      ->check(CLI::IsMember({"y", "z"}));
  auto* units_option = sub->add_option("--units", *units, "source length unit m, cm, mm or in (default: BVH guessed from the skeleton's height, others m)")
      ->check(CLI::IsMember({"m", "cm", "mm", "in"}));
  sub->add_option("--scale", *scale, "metres per source unit (CMU BVH: 0.056444)")
      ->check(positive())->excludes(units_option);
  sub->add_option("--mean", o.mean, "Mean.npy [263]: undo HumanML3D feature normalisation (with --std)")->check(input_file());
  sub->add_option("--std", o.std, "Std.npy [263]: undo HumanML3D feature normalisation (with --mean)")->check(input_file());
  sub->add_flag("--strict", request->strict, "the first bad file fails the import (exit 1, no output)");
  sub->add_flag("--no-sanity", *no_sanity,
                "import sequences that fail the plausibility checks (head above the pelvis in most "
                "frames, a standing height of 0.5-2.5 m, joints under 20 m/s) instead of skipping them");
  sub->add_option("--threads", request->threads, "threads reading files (default 0: all cores)")->check(non_negative());
  sub->add_flag("--resume", request->resume,
                "continue an interrupted import of the same sources and options from OUTPUT.partial (or start one): "
                "a corpus checkpointed every 2 s, renamed to OUTPUT when complete");
  sub->add_option("--checkpoint-files", request->checkpoint_files,
                  "with --resume: checkpoint at least every N files read (default 10000; also every 2 s)")
      ->check(positive());
  sub->add_flag("-f,--force", request->force, "overwrite an existing output; without --resume also remove OUTPUT.partial");
  sub->add_flag("-q,--quiet", request->quiet, "no progress bar");
  sub->callback([request, format, up_axis, units, scale, fps, no_sanity] {
    request->check_plausibility = !*no_sanity;
    ImportOptions& options = request->options;
    options.format = import_format_from_id(*format);
    if (*fps > 0) options.fps = *fps;
    if (!up_axis->empty()) options.up_axis = up_axis_from_id(*up_axis);
    if (!units->empty()) options.metres_per_unit = metres_per_unit(*units);
    if (*scale > 0) options.metres_per_unit = *scale;
    print_import_report(*request, run_import(*request));
  });
}

}  // namespace kpe::cli
