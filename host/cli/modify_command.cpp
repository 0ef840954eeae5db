// kpe modify: set a phrase to a sign over a span of frames and let the
// joint space make the motion to match.
#include "host/cli/commands.h"
#include "host/cli/joint_options.h"

namespace kpe::cli {

void add_modify_command(CLI::App& app) {
  auto request = std::make_shared<JointRequest>();
  request->command = JointCommand::modify;
  CLI::App* sub = add_joint_subcommand(
      app, "modify", "Modify motion by editing its KP through a joint-space model", request);
  sub->add_option("--edit", request->edits,
                  "\"SEQUENCE PHRASE SIGN FIRST LAST\": phrase (pp:left_wrist:ud or its text) to +1, -1 or 0 over "
                  "frames FIRST..LAST (inclusive, 0-based); repeatable")
      ->required();
}

}  // namespace kpe::cli
