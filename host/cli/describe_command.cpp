// kpe describe: a KP file or a motion corpus in words (phrase runs as
// sentences), as JSON with every run, or as an SVG timeline.
#include <array>
#include <cstdio>
#include <memory>

#include "engine/describe/kp_timeline_svg.h"
#include "engine/describe/salient_rows.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/cli/criterion_options.h"
#include "host/hdf5/same_file.h"
#include "host/describe/describe_json.h"
#include "host/describe/describe_run.h"
#include "host/hdf5/atomic_output.h"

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
  std::vector<std::string> types;  // --types
  int top = 0;
  CriterionOptions criterion;
  int min_run = 5;
  bool force = false;
};

std::vector<PhraseType> phrase_types(const std::vector<std::string>& ids) {
  std::vector<PhraseType> out;
  for (const std::string& id : ids)
    for (int t = 0; t < kNumPhraseTypes; ++t)
      if (type_id(static_cast<PhraseType>(t)) == id) out.push_back(static_cast<PhraseType>(t));
  return out;
}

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
  sub->add_option("--min-run", o->min_run, "frames a phrase's sign must last to count (default 5)");
  add_criterion_options(sub, o->criterion, Criterion::amplitude);
  add_memory_option(sub, o->memory_mb);
  sub->add_option("--svg", o->svg,
                  "write the KP timeline of the sequence as SVG, and nothing on stdout unless --text or --json is "
                  "given (needs --name unless the file has one sequence)")
      ->check(output_path());
  sub->add_option("--types", o->types, "SVG: rows of these phrase types only, e.g. pp,lap (default: all)")
      ->delimiter(',')
      ->allow_extra_args(false)  // the list is one argument: the input may follow
      ->check(CLI::IsMember({"pp", "pdp", "prpp", "lop", "lap", "gvp"}));
  sub->add_option("--top", o->top, "SVG: the N rows of largest amplitude (over their type's minimum; default 0: all)")
      ->check(non_negative());
  // Corpus input only: how its KP is extracted (a KP file holds its own).
  sub->add_option("--device", o->device, "corpus input: cpu, vulkan, vulkan:N or auto (default)");
  sub->add_option("--profile", o->profile, "corpus input: paper (default) or official phrase definitions")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threshold", o->request.threshold, "corpus input: class threshold (default: the profile's)")
      ->check(non_negative());
  sub->add_flag("-f,--force", o->force, "overwrite an existing SVG");
  sub->callback([o] {
    DescribeRequest& r = o->request;
    r.criterion = criterion_settings(o->criterion, o->min_run);
    r.note = [](const std::string& note) { std::fprintf(stderr, "kpe describe: note: %s\n", one_line(note).c_str()); };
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
    const std::vector<PhraseType> types = phrase_types(o->types);
    describe_each(r, [&](const DescribeResult& header, DescribedMotion&& m) {
      if (!o->svg.empty()) {
        const Catalog& catalog = Catalog::get(header.profile);
        // Rows: the phrases described; under sign in column order, as
        // before amplitudes, else the largest first.
        const bool by_salience = m.description.criterion != Criterion::sign;
        write_text_output(o->svg,
                          kp_timeline_svg(*m.timeline, catalog, header.available,
                                          {m.name, m.kp_fps, o->min_run,
                                           salient_rows(m.description, types, o->top, by_salience, catalog)}),
                          o->force);
      }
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
