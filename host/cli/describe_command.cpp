// kpe describe: a KP file or a motion corpus in words (phrase runs as
// sentences), as JSON with every run, or as an SVG timeline.
#include <array>
#include <cstdio>
#include <memory>

#include "engine/describe/kp_timeline_svg.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/hdf5/same_file.h"
#include "host/kpg/describe_json.h"
#include "host/kpg/describe_run.h"
#include "host/kpg/kpg_report.h"

namespace kpe::cli {
namespace {

struct DescribeOptions {
  DescribeRequest request;
  std::string device = "auto";
  std::string profile = "paper";
  bool json = false, text = false;
  int max_phrases = 8;
  int64_t memory_mb = 256;
  std::string svg;
  bool force = false;
};

}  // namespace

void add_describe_command(CLI::App& app) {
  auto o = std::make_shared<DescribeOptions>();
  CLI::App* sub = app.add_subcommand("describe", "Describe motions in words: their phrase runs, in time order");
  sub->add_option("input", o->request.input, "KP file or motion corpus .h5 (a corpus is extracted first)")->required();
  sub->add_option("--name", o->request.name, "the sequence to describe (default: every sequence)");
  CLI::Option* json = sub->add_flag("--json", o->json, "JSON with every run and sentence instead of text");
  sub->add_flag("--text", o->text, "the text on stdout: the default, but for --svg alone")->excludes(json);
  sub->add_option("--max-phrases", o->max_phrases, "text form: phrases per time span, most salient first (default 8; 0: all)")
      ->check(non_negative());
  sub->add_option("--min-run", o->request.min_run, "frames a phrase's sign must last to count (default 5)");
  add_memory_option(sub, o->memory_mb);
  sub->add_option("--svg", o->svg,
                  "write the KP timeline of the sequence as SVG, and nothing on stdout unless --text or --json is "
                  "given (needs --name unless the file has one sequence)")
      ->check(output_path());
  // Corpus input only: how its KP is extracted (a KP file holds its own).
  sub->add_option("--device", o->device, "corpus input: cpu, vulkan, vulkan:N or auto (default)");
  sub->add_option("--profile", o->profile, "corpus input: paper (default) or official phrase definitions")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threshold", o->request.threshold, "corpus input: class threshold (default: the profile's)")
      ->check(non_negative());
  sub->add_flag("-f,--force", o->force, "overwrite an existing SVG");
  sub->callback([o] {
    DescribeRequest& r = o->request;
    r.device = o->device;
    r.profile = profile_from_id(o->profile);
    r.memory_budget = o->memory_mb << 20;
    // What one sequence's description keeps comes out of --memory too: a
    // KP file of a few megabytes can hold tens of millions of runs.
    r.max_runs = r.memory_budget / kDescribedRunBytes;
    r.timeline = !o->svg.empty();
    if (!o->svg.empty()) check_output_is_not_input(o->svg, std::array{r.input});
    // One output unless both are asked for: --svg alone writes the SVG only.
    const bool text = o->text || (!o->json && o->svg.empty());
    // Written as each motion is described, so that one is held at a time.
    const auto write = [](std::string_view text) { std::fwrite(text.data(), 1, text.size(), stdout); };
    DescribeJsonWriter json(write);
    describe_each(r, [&](const DescribeResult& header, DescribedMotion&& m) {
      if (!o->svg.empty())
        write_text_output(o->svg,
                          kp_timeline_svg(*m.timeline, Catalog::get(header.profile), header.available,
                                          {m.name, m.description.fps, r.min_run}),
                          o->force);
      if (o->json) {
        json.add(Catalog::get(header.profile), m);
      } else if (text) {
        // The name is file content: escaped as in error lines, so that it
        // cannot drive the terminal or forge a line of the description.
        write(one_line(m.name) + " (" + std::to_string(m.description.frames) + " frames)\n" +
              description_text(m.description, o->max_phrases));
      }
    });
    if (o->json) json.finish();
  });
}

}  // namespace kpe::cli
