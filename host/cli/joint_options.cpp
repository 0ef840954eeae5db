#include "host/cli/joint_options.h"

#include <cstdio>

#include "host/cli/common_options.h"

namespace kpe::cli {

CLI::App* add_joint_subcommand(CLI::App& app, const char* name, const char* description,
                               const std::shared_ptr<JointRequest>& request) {
  CLI::App* sub = app.add_subcommand(name, description);
  sub->add_option("corpus", request->corpus, "input corpus .h5 (kpe import)")->required()->check(input_file());
  sub->add_option("-o,--output", request->output, "output .h5")->required()->check(output_path());
  sub->add_option("--model", request->model,
                  "joint-space model .h5 (tools/train_joint_space.py --export; models/joint_space.h5)")
      ->required()->check(input_file());
  sub->add_option("--device", request->device, "cpu, vulkan, vulkan:N or auto (default)");
  sub->add_option("--batch", request->batch, "sequences per model call (default 64)")->check(positive());
  sub->add_option("--threads", request->threads, "CPU threads (default 0: all cores)")->check(non_negative());
  sub->add_flag("-f,--force", request->force, "overwrite an existing output");
  sub->add_flag("-q,--quiet", request->quiet, "no progress bar");
  sub->callback([request] {
    const JointSummary s = run_joint(*request);
    std::printf("%s: %lld sequences, %lld frames on %s in %.2f s (%lld batches)\n", request->output.c_str(),
                static_cast<long long>(s.sequences), static_cast<long long>(s.frames), s.device.c_str(), s.seconds,
                static_cast<long long>(s.batches));
  });
  return sub;
}

}  // namespace kpe::cli
