// kpe view: sequences of a motion corpus as one self-contained HTML page:
// the skeleton in 3D with its phrase timeline and description, optionally
// beside the same sequences of a second corpus.
#include <cstdio>
#include <memory>

#include "engine/base/format_bytes.h"
#include "engine/base/shown_text.h"

#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/view/view_page.h"

namespace kpe::cli {
namespace {

struct ViewOptions {
  ViewRequest request;
  std::string profile = "paper";
  std::string output;
  bool force = false;
};

}  // namespace

void add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  ViewRequest& r = o->request;
  CLI::App* sub = app.add_subcommand("view", "Write an HTML page that plays motions in 3D with their phrase timelines");
  sub->add_option("input", r.input, "motion corpus .h5 (phrases extracted on the CPU)")->required()->check(input_file());
  sub->add_option("--name", r.names, "a sequence to show (repeatable; default: the first --max-sequences)");
  sub->add_option("--compare", r.compare,
                  "a second corpus with the same names (decoded, interpolated, modified): shown beside each, the "
                  "phrases that differ marked")
      ->check(input_file());
  sub->add_option("-o,--output", o->output, "the HTML page")->check(output_path())->required();
  sub->add_option("--max-sequences", r.max_sequences, "sequences shown without --name (default 50)")
      ->check(between(1, 100000));
  sub->add_option("--max-frames", r.max_frames,
                  "KP frames (30 fps) embedded in all, both corpora counted; a sequence past it is cut (default 18000)")
      ->check(between(2, 10000000));
  sub->add_option("--min-run", r.min_run, "frames a phrase's sign must last to be a row and a description's run (default 5)")
      ->check(between(1, 1000000));
  sub->add_option("--profile", o->profile, "paper (default) or official phrase definitions")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threads", r.threads, "threads for reading and extraction (default 0: all cores)")
      ->check(non_negative());
  sub->add_flag("-f,--force", o->force, "overwrite an existing output");
  sub->callback([o] {
    o->request.profile = profile_from_id(o->profile);
    const ViewPage page = write_view_page(o->request, o->output, o->force);
    // The output path is the user's own argument, but it may hold anything:
    // printed as error lines print it.
    std::printf("%s: %lld of %lld sequences, %lld frames at 30 fps, %s\n", one_line(o->output).c_str(),
                static_cast<long long>(page.motions), static_cast<long long>(page.sequences),
                static_cast<long long>(page.frames), format_bytes(page.html.size()).c_str());
  });
}

}  // namespace kpe::cli
