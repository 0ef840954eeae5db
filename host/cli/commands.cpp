#include "host/cli/commands.h"

#include <cstdio>
#include <memory>

#include "engine/catalog.h"
#include "engine/error.h"
#include "engine/skeleton.h"
#include "engine/synthetic_motion.h"
#include "host/extract_run.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/file_info.h"
#include "host/verify_run.h"
#include "host/vulkan/device_select.h"

namespace kpe::cli {
namespace {

int g_exit_status = 0;

struct CommonOptions {
  std::string profile = "paper";
  std::optional<double> threshold;
  std::string device;
  int64_t memory_mb = 256;
  bool quiet = false;
};

void add_common_options(CLI::App* sub, CommonOptions& o) {
  sub->add_option("--profile", o.profile, "phrase definitions: paper (default) or official (the released code)")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threshold", o.threshold,
                  "class 0 below this |indicator| (default: paper 1e-4, official 1e-3)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--memory", o.memory_mb, "memory for batches in flight, MB (default 256)")
      ->check(CLI::Range(int64_t{16}, int64_t{1} << 20));
  sub->add_flag("-q,--quiet", o.quiet, "no progress bar");
}

void print_extract_summary(const ExtractRequest& r, const ExtractSummary& s) {
  std::printf("%s: %lld sequences, %lld frames at 30 fps on %s in %.2f s (%.2f M frames/s)\n",
              r.output.c_str(), static_cast<long long>(s.sequences), static_cast<long long>(s.frames),
              s.device.c_str(), s.total_seconds, s.frames / std::max(s.total_seconds, 1e-9) / 1e6);
  std::printf("  stage busy time: read %.2f s, extract %.2f s, write %.2f s (%lld batches)\n",
              s.read_seconds, s.compute_seconds, s.write_seconds, static_cast<long long>(s.batches));
}

CorpusData corpus_data_of(const MotionBatch& batch) {
  CorpusData data;
  data.skeleton = "kp17";
  data.fps = kKpFps;
  data.num_joints = kNumJoints;
  data.joints = batch.joints;
  data.offsets = batch.offsets;
  data.names = batch.names;
  data.texts = batch.texts;
  return data;
}

}  // namespace

int exit_status() { return g_exit_status; }
void set_exit_status(int status) { g_exit_status = status; }

void add_extract_command(CLI::App& app) {
  auto request = std::make_shared<ExtractRequest>();
  auto common = std::make_shared<CommonOptions>();
  auto compression = std::make_shared<std::string>("scaleoffset");
  common->device = "auto";
  CLI::App* sub = app.add_subcommand("extract", "Extract Kinematic Phrases from a motion corpus (HDF5)");
  sub->add_option("corpus", request->corpus, "motion corpus .h5 (/joints, /offsets, /names)")->required();
  sub->add_option("-o,--output", request->output, "KP output .h5")->required();
  sub->add_option("--device", common->device, "cpu, vulkan, vulkan:N or auto (default)");
  add_common_options(sub, *common);
  sub->add_flag("--indicators", request->indicators, "also store the float32 indicators (/indicators)");
  sub->add_flag("-f,--force", request->force, "overwrite an existing output");
  sub->add_option("--compression", *compression, "/kp storage: scaleoffset (default), scaleoffset+gzip, gzip, none")
      ->check(CLI::IsMember({"scaleoffset", "scaleoffset+gzip", "gzip", "none"}));
  sub->add_option("--threads", request->threads, "CPU threads (default: all cores)")->check(CLI::NonNegativeNumber);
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

void add_info_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto devices = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand("info", "Describe a corpus or KP file, or list Vulkan devices");
  sub->add_option("file", *path, "corpus or KP .h5 file");
  sub->add_flag("--json", *json, "machine-readable output");
  sub->add_flag("--devices", *devices, "list Vulkan devices and their limits");
  sub->callback([path, json, devices] {
    if (*devices) {
      std::fputs(vk::format_device_list(vk::list_devices()).c_str(), stdout);
      return;
    }
    if (path->empty()) throw Error("info: give a FILE.h5 or --devices");
    std::fputs((*json ? describe_h5(*path).dump(2) + "\n" : describe_h5_text(*path)).c_str(), stdout);
  });
}

void add_sample_command(CLI::App& app) {
  auto output = std::make_shared<std::string>();
  auto spec = std::make_shared<SyntheticCorpusSpec>();
  auto force = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "sample", "Write the built-in sample corpus: procedural walkers in kp17 joints, 30 fps, metres, z up");
  sub->add_option("-o,--output", *output, "corpus .h5 to write")->required();
  sub->add_option("--sequences", spec->sequences, "number of sequences (default 256)")->check(CLI::PositiveNumber);
  sub->add_option("--min-frames", spec->min_frames, "shortest sequence (default 30)")->check(CLI::Range(2, 1 << 24));
  sub->add_option("--max-frames", spec->max_frames, "longest sequence (default 300)")->check(CLI::Range(2, 1 << 24));
  sub->add_option("--seed", spec->seed, "random seed (default 1)");
  sub->add_flag("-f,--force", *force, "overwrite an existing output");
  sub->callback([output, spec, force] {
    if (spec->max_frames < spec->min_frames) throw Error("sample: --max-frames is below --min-frames");
    const MotionBatch batch = synthetic_corpus(*spec);
    write_corpus(*output, corpus_data_of(batch), *force);
    std::printf("%s: %lld sequences, %lld frames (kp17, 30 fps)\n", output->c_str(),
                static_cast<long long>(batch.sequences()), static_cast<long long>(batch.frames()));
  });
}

}  // namespace kpe::cli
