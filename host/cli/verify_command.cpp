// kpe verify: the CPU reference against a Vulkan device over a corpus.
#include <cstdio>
#include <memory>

#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/extract/verify_run.h"

namespace kpe::cli {

void add_verify_command(CLI::App& app) {
  auto request = std::make_shared<VerifyRequest>();
  auto common = std::make_shared<CommonOptions>();
  common->device = "vulkan";
  CLI::App* sub = app.add_subcommand(
      "verify", "Run the CPU reference and a Vulkan device on a corpus and compare them per phrase type");
  sub->add_option("corpus", request->corpus, "motion corpus .h5")->required();
  sub->add_option("--device", common->device, "vulkan (default) or vulkan:N");
  add_common_options(sub, *common);
  sub->callback([request, common] {
    request->device = common->device;
    request->profile = profile_from_id(common->profile);
    request->threshold = common->threshold;
    request->memory_budget = common->memory_mb << 20;
    request->quiet = common->quiet;
    const VerifyReport report = run_verify(*request);
    std::fputs(format_verify_report(report).c_str(), stdout);
    if (!report.comparison.ok()) set_exit_status(1);
  });
}

}  // namespace kpe::cli
