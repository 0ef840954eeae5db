// kpe sample: the built-in procedural corpus.
#include <cstdio>
#include <memory>

#include "engine/base/error.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/hdf5/corpus_file.h"

namespace kpe::cli {

void add_sample_command(CLI::App& app) {
  auto output = std::make_shared<std::string>();
  auto spec = std::make_shared<SyntheticCorpusSpec>();
  auto force = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "sample", "Write the built-in sample corpus: procedural walkers in kp17 joints, 30 fps, metres, z up");
  sub->add_option("-o,--output", *output, "corpus .h5 to write")->check(output_path())->required();
  sub->add_option("--sequences", spec->sequences, "number of sequences (default 256)")->check(positive());
  sub->add_option("--min-frames", spec->min_frames, "shortest sequence (default 30)")->check(between(2, 1 << 24));
  sub->add_option("--max-frames", spec->max_frames, "longest sequence (default 300)")->check(between(2, 1 << 24));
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
