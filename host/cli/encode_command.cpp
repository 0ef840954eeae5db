// kpe encode: motion features or Kinematic Phrases -> latents (mu, logvar).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/encode/encode_run.h"

namespace kpe::cli {

void add_encode_command(CLI::App& app) {
  auto request = std::make_shared<EncodeRequest>();
  CLI::App* sub = app.add_subcommand(
      "encode", "Encode sequences with a transformer motion/KP encoder (HDF5 weights) into latents for decode");
  sub->add_option("--weights", request->weights, "encoder weights .h5 (/encoder, tools/export_model.py)")->required();
  sub->add_option("--features", request->features,
                  "features .h5 (/x, /offsets, optional /names, /labels; kpe decode's output; a KP file)")
      ->required();
  sub->add_option("-o,--output", request->output, "output .h5 (/mu, /logvar, /z, /lengths, /names, /y)")
      ->required()->check(output_path());
  sub->add_option("--device", request->device, "cpu, vulkan, vulkan:N or auto (default)");
  sub->add_option("--batch", request->batch, "sequences per encoder call (default 256)")->check(positive());
  sub->add_option("--threads", request->threads, "CPU threads (default 0: all cores)")->check(non_negative());
  sub->add_flag("-f,--force", request->force, "overwrite an existing output");
  sub->add_flag("-q,--quiet", request->quiet, "no progress bar");
  sub->callback([request] {
    const EncodeSummary s = run_encode(*request);
    std::printf("%s: %lld sequences, %lld frames on %s in %.2f s (%.1f sequences/s encoding, %lld batches)\n",
                request->output.c_str(), static_cast<long long>(s.sequences), static_cast<long long>(s.frames),
                s.device.c_str(), s.total_seconds, s.sequences / std::max(s.encode_seconds, 1e-9),
                static_cast<long long>(s.batches));
  });
}

}  // namespace kpe::cli
