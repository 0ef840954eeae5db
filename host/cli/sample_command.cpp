// kpe sample: the built-in procedural corpus, written as it is made.
#include <cstdio>
#include <memory>

#include "engine/base/error.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/hdf5/corpus_writer.h"
#include "host/pipeline/progress.h"

namespace kpe::cli {

void add_sample_command(CLI::App& app) {
  auto output = std::make_shared<std::string>();
  auto spec = std::make_shared<SyntheticCorpusSpec>();
  auto force = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "sample", "Write the built-in sample corpus: procedural walkers in kp17 joints, 30 fps, metres, z up");
  sub->add_option("-o,--output", *output, "corpus .h5 to write")->check(output_path())->required();
  sub->add_option("--sequences", spec->sequences, "number of sequences (default 256)")->check(positive());
  sub->add_option("--min-frames", spec->min_frames, "shortest sequence (default 30)")->check(between(2, 1 << 24));
  sub->add_option("--max-frames", spec->max_frames, "longest sequence (default 300)")->check(between(2, 1 << 24));
  sub->add_option("--seed", spec->seed, "random seed (default 1)");
  sub->add_flag("-f,--force", *force, "overwrite an existing output");
  sub->add_flag("-q,--quiet", *quiet, "no progress bar");
  sub->callback([output, spec, force, quiet] {
    if (spec->max_frames < spec->min_frames) throw Error("sample: --max-frames is below --min-frames");
    // Streamed: each sequence is written as it is made, so memory does not
    // grow with the corpus but for its per-sequence tables (names, offsets).
    // The total is known first, for the contiguous /joints write_corpus
    // would store.
    const int64_t total_frames = synthetic_corpus_frames(*spec);
    CorpusWriter writer(*output, {.skeleton = "kp17", .num_joints = kNumJoints, .fps = kKpFps}, *force,
                        {.total_frames = total_frames});
    // A bar like the other bulk commands': a sample of millions of frames
    // takes a while.
    Progress progress("sample", total_frames, *quiet, "frames");
    for_each_synthetic_sequence(*spec, [&](const std::string& name, std::vector<float> joints) {
      writer.append(name, joints);
      progress.advance(static_cast<int64_t>(joints.size() / (kNumJoints * 3)));
    });
    writer.commit();
    progress.finish();
    std::printf("%s: %lld sequences, %lld frames (kp17, 30 fps)\n", output->c_str(),
                static_cast<long long>(writer.sequences()), static_cast<long long>(writer.frames()));
  });
}

}  // namespace kpe::cli
