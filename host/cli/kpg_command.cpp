// kpe kpg: the Kinematic Prompt Generation benchmark. `prompts` writes the
// prompts generated from the catalog; `eval` scores generated motions
// against their prompts.
#include <array>
#include <cstdio>
#include <memory>
#include <utility>

#include "engine/kpg/prompt_generation.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/cli/criterion_options.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/same_file.h"
#include "host/kpg/kpg_report.h"

namespace kpe::cli {
namespace {

struct PromptsOptions {
  std::string output;
  uint64_t seed = 0;
  std::optional<int> pairs;
  std::string wording = "release";
  bool force = false;
};

void add_prompts_command(CLI::App* kpg) {
  auto o = std::make_shared<PromptsOptions>();
  CLI::App* sub = kpg->add_subcommand("prompts", "Write the KPG prompts generated from the phrase catalog, one per line");
  sub->add_option("-o,--output", o->output, "prompt file (default: stdout)")->check(output_path());
  sub->add_option("--seed", o->seed, "seed of the sampled sequence and simultaneous pairs (default 0)");
  sub->add_option("--pairs", o->pairs, "phrase pairs per pair block, 8 prompts each (default: 391 sequence, 390 simultaneous, as released)")
      ->check(non_negative());
  sub->add_option("--wording", o->wording, "release (default: exactly as kpg.txt) or fixed (completes \"towards Y then away from Y\")")
      ->check(CLI::IsMember({"release", "fixed"}));
  sub->add_flag("-f,--force", o->force, "overwrite an existing output");
  sub->callback([o] {
    PromptGenerationOptions g{.seed = o->seed};
    if (o->pairs) g.sequence_pairs = g.simultaneous_pairs = *o->pairs;
    const FlipWording wording = o->wording == "fixed" ? FlipWording::fixed : FlipWording::release;
    std::string text;
    for (const Prompt& p : generate_prompts(g)) text += prompt_text(p, Catalog::get(Profile::paper), wording) + "\n";
    if (o->output.empty()) std::fwrite(text.data(), 1, text.size(), stdout);
    else write_text_output(o->output, text, o->force);
  });
}

struct EvalOptions {
  KpgEvalRequest request;
  CommonOptions common;
  CriterionOptions criterion;
  std::string json, csv, markdown;
  bool force = false;
};

void add_eval_command(CLI::App* kpg) {
  auto o = std::make_shared<EvalOptions>();
  o->common.device = "auto";
  CLI::App* sub = kpg->add_subcommand("eval", "Score generated motions against their KPG prompts");
  sub->add_option("--motions", o->request.motions, "motion corpus .h5, one generated motion per prompt")->required();
  sub->add_option("--prompts", o->request.prompts,
                  "prompt file (e.g. kpg.txt); /names then hold 0-based line numbers, optionally after rep{r}/ "
                  "(default: the prompts are the corpus's /texts)")
      ->check(input_file());
  sub->add_option("-o,--output", o->json, "JSON report: score and every sample")->check(output_path());
  sub->add_option("--csv", o->csv, "CSV of the samples")->check(output_path());
  sub->add_option("--markdown", o->markdown, "Markdown table row of the headline numbers")->check(output_path());
  sub->add_option("--min-run", o->request.min_run, "frames a phrase's sign must last to count (default 5, the paper's)");
  add_criterion_options(sub, o->criterion, Criterion::sign,
                        "the criterion of hit, per_type, per_category and replications (accuracy is always sign's, "
                        "accuracy_amplitude amplitude's)");
  sub->add_option("--device", o->common.device, "cpu, vulkan, vulkan:N or auto (default)");
  add_common_options(sub, o->common);
  sub->add_option("--threads", o->request.threads, "threads (default 0: all cores)")->check(non_negative());
  sub->add_flag("-f,--force", o->force, "overwrite existing outputs");
  sub->callback([o] {
    KpgEvalRequest& r = o->request;
    r.device = o->common.device;
    r.profile = profile_from_id(o->common.profile);
    r.threshold = o->common.threshold;
    r.memory_budget = o->common.memory_mb << 20;
    r.quiet = o->common.quiet;
    const CriterionSettings criteria = criterion_settings(o->criterion, r.min_run);
    r.criterion = criteria.criterion;
    r.min_amplitude = criteria.min_amplitude;
    // Outputs are checked before the run so that a refused one costs nothing.
    const std::array<std::pair<std::string, std::string>, 3> outputs{
        {{"-o", o->json}, {"--csv", o->csv}, {"--markdown", o->markdown}}};
    check_distinct_outputs(outputs);
    for (const std::string* path : {&o->json, &o->csv, &o->markdown})
      if (!path->empty()) {
        check_output_is_not_input(*path, std::array{r.motions, r.prompts});
        AtomicOutput(*path, o->force);
      }
    const KpgEvalResult result = run_kpg_eval(r);
    if (!o->json.empty()) write_text_output(o->json, kpg_report_json(result), o->force);
    if (!o->csv.empty()) write_text_output(o->csv, kpg_samples_csv(result), o->force);
    if (!o->markdown.empty()) write_text_output(o->markdown, kpg_markdown_row(result), o->force);
    const std::string table = kpg_table(result) + kpg_markdown_row(result);
    std::fwrite(table.data(), 1, table.size(), stdout);
  });
}

}  // namespace

void add_kpg_command(CLI::App& app) {
  CLI::App* kpg = app.add_subcommand("kpg", "Kinematic Prompt Generation benchmark: prompts and evaluation");
  kpg->require_subcommand(1);
  add_prompts_command(kpg);
  add_eval_command(kpg);
}

}  // namespace kpe::cli
