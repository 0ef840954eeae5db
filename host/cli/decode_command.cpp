// kpe decode: latents -> decoded motion features or Kinematic Phrases.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/decode/decode_run.h"

namespace kpe::cli {

void add_decode_command(CLI::App& app) {
  auto request = std::make_shared<DecodeRequest>();
  auto threshold = std::make_shared<double>(0.0);
  CLI::App* sub = app.add_subcommand("decode", "Decode latents with a transformer motion/KP decoder (HDF5 weights)");
  sub->add_option("--weights", request->weights, "decoder weights .h5 (/decoder, tools/export_model.py)")->required();
  sub->add_option("--latents", request->latents, "latents .h5 (/z, /lengths, optional /names, /y)")->required();
  sub->add_option("-o,--output", request->output, "output .h5 (/out, /offsets, /names, /kp), or a corpus with --to-corpus")
      ->required()->check(output_path());
  sub->add_option("--device", request->device, "cpu, vulkan, vulkan:N or auto (default)");
  sub->add_option("--batch", request->batch, "sequences per decoder call (default 256)")->check(positive());
  CLI::Option* threshold_option =
      sub->add_option("--threshold", *threshold, "KP decoders: |value| below it is class 0 (default 1e-4)");
  sub->add_flag("--to-corpus", request->to_corpus,
                "humanml3d decoders: write a motion corpus of the recovered joints (20 fps, y up)");
  sub->add_option("--mean", request->mean_path, "with --to-corpus: HumanML3D Mean.npy to undo the normalisation")
      ->check(input_file());
  sub->add_option("--std", request->std_path, "with --to-corpus: HumanML3D Std.npy")->check(input_file());
  sub->add_option("--threads", request->threads, "CPU threads (default 0: all cores)")->check(non_negative());
  sub->add_flag("-f,--force", request->force, "overwrite an existing output");
  sub->add_flag("-q,--quiet", request->quiet, "no progress bar");
  sub->callback([request, threshold, threshold_option] {
    if (threshold_option->count() > 0) request->threshold = *threshold;
    const DecodeSummary s = run_decode(*request);
    std::printf("%s: %lld sequences, %lld frames on %s in %.2f s (%.1f sequences/s decoding, %lld batches)\n",
                request->output.c_str(), static_cast<long long>(s.sequences), static_cast<long long>(s.frames),
                s.device.c_str(), s.total_seconds, s.sequences / std::max(s.decode_seconds, 1e-9),
                static_cast<long long>(s.batches));
  });
}

}  // namespace kpe::cli
