// kpe reconstruct: a corpus through the joint space's motion VAE (motion ->
// z_m -> motion), or with --kp its KP through the KP VAE (KP -> z_p -> KP).
#include "host/cli/commands.h"
#include "host/cli/joint_options.h"

namespace kpe::cli {

void add_reconstruct_command(CLI::App& app) {
  auto request = std::make_shared<JointRequest>();
  request->command = JointCommand::reconstruct;
  CLI::App* sub = add_joint_subcommand(
      app, "reconstruct", "Reconstruct a corpus through a joint-space model (motion -> z_m -> motion)", request);
  sub->add_flag("--kp", request->kp, "reconstruct the KP instead (KP -> z_p -> KP): a KP file as kpe extract writes");
}

}  // namespace kpe::cli
