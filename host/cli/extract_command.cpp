// kpe extract: a motion corpus -> its Kinematic Phrases.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/extract/extract_run.h"

namespace kpe::cli {
namespace {

void print_extract_summary(const ExtractRequest& r, const ExtractSummary& s) {
  std::printf("%s: %lld sequences, %lld frames at 30 fps on %s in %.2f s (%.2f M frames/s)\n",
              r.output.c_str(), static_cast<long long>(s.sequences), static_cast<long long>(s.frames),
              s.device.c_str(), s.total_seconds, s.frames / std::max(s.total_seconds, 1e-9) / 1e6);
  std::printf("  stage busy time: read %.2f s, extract %.2f s, write %.2f s (%lld batches)\n",
              s.read_seconds, s.compute_seconds, s.write_seconds, static_cast<long long>(s.batches));
}

}  // namespace

void add_extract_command(CLI::App& app) {
  auto request = std::make_shared<ExtractRequest>();
  auto common = std::make_shared<CommonOptions>();
  auto compression = std::make_shared<std::string>("scaleoffset");
  common->device = "auto";
  CLI::App* sub = app.add_subcommand("extract", "Extract Kinematic Phrases from a motion corpus (HDF5)");
  sub->add_option("corpus", request->corpus, "motion corpus .h5 (/joints, /offsets, /names)")->required();
  sub->add_option("-o,--output", request->output, "KP output .h5")->check(output_path())->required();
  sub->add_option("--device", common->device, "cpu, vulkan, vulkan:N or auto (default)");
  add_common_options(sub, *common);
  sub->add_flag("--indicators", request->indicators, "also store the float32 indicators (/indicators)");
  sub->add_flag("-f,--force", request->force, "overwrite an existing output");
  sub->add_option("--compression", *compression, "/kp storage: scaleoffset (default), scaleoffset+gzip, gzip, none")
      ->check(CLI::IsMember({"scaleoffset", "scaleoffset+gzip", "gzip", "none"}));
  sub->add_option("--threads", request->threads, "threads for conformance, CPU extraction and chunk encoding (default 0: all cores)")->check(non_negative());
  sub->callback([request, common, compression] {
    request->device = common->device;
    request->profile = profile_from_id(common->profile);
    request->threshold = common->threshold;
    request->memory_budget = common->memory_mb << 20;
    request->quiet = common->quiet;
    request->compression = kp_compression_from_id(*compression);
    print_extract_summary(*request, run_extract(*request));
  });
}

}  // namespace kpe::cli
