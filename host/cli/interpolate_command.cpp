// kpe interpolate: the paper's KP-mediated interpolation of masked frames.
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/cli/joint_options.h"

namespace kpe::cli {

void add_interpolate_command(CLI::App& app) {
  auto request = std::make_shared<JointRequest>();
  request->command = JointCommand::interpolate;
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

}  // namespace kpe::cli
