// kpe reconstruct, kpe interpolate and kpe modify: a corpus through a
// joint-space model (host/joint/joint_run.h), each command its options on
// the shared ones of joint_options.h.
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/cli/joint_options.h"

namespace kpe::cli {
namespace {

std::shared_ptr<JointRequest> request_for(JointCommand command) {
  auto request = std::make_shared<JointRequest>();
  request->command = command;
  return request;
}

}  // namespace

// Motion -> z_m -> motion, or with --kp KP -> z_p -> KP.
void add_reconstruct_command(CLI::App& app) {
  const auto request = request_for(JointCommand::reconstruct);
  CLI::App* sub = add_joint_subcommand(
      app, "reconstruct", "Reconstruct a corpus through a joint-space model (motion -> z_m -> motion)", request);
  sub->add_flag("--kp", request->kp, "reconstruct the KP instead (KP -> z_p -> KP): a KP file as kpe extract writes");
}

// The paper's KP-mediated interpolation of masked frames.
void add_interpolate_command(CLI::App& app) {
  const auto request = request_for(JointCommand::interpolate);
  auto ratio = std::make_shared<double>(0.0);
  CLI::App* sub = add_joint_subcommand(
      app, "interpolate", "Interpolate masked frames through a joint-space model (motion and KP -> motion)", request);
  CLI::Option* ratio_option =
      sub->add_option("--mask-ratio", *ratio, "mask this share of each sequence's frames at random (0 to 1)");
  sub->add_option("--seed", request->seed, "seed of the random mask (default 0)")->needs(ratio_option);
  sub->add_option("--mask", request->mask_file, "mask .h5 (/mask [corpus frames]: 1 masked, 0 known)")
      ->check(input_file())->excludes(ratio_option);
  sub->parse_complete_callback([request, ratio, ratio_option] {
    if (ratio_option->count() > 0) request->mask_ratio = *ratio;
  });
}

// A phrase set to a sign over a span of frames, the motion made to match.
void add_modify_command(CLI::App& app) {
  const auto request = request_for(JointCommand::modify);
  CLI::App* sub =
      add_joint_subcommand(app, "modify", "Modify motion by editing its KP through a joint-space model", request);
  sub->add_option("--edit", request->edits,
                  "\"SEQUENCE PHRASE SIGN FIRST LAST\": phrase (pp:left_wrist:ud or its text) to +1, -1 or 0 over "
                  "frames FIRST..LAST (inclusive, 0-based); repeatable")
      ->required();
}

}  // namespace kpe::cli
