// kpe find: where a KPG prompt or a conjunction of phrases holds in a KP
// file or a motion corpus, with frames, seconds and amplitude; answered
// from the input's run index (built on the first query).
#include <cstdio>
#include <memory>

#include "engine/base/error.h"
#include "host/cli/commands.h"
#include "host/cli/common_options.h"
#include "host/cli/criterion_options.h"
#include "host/find/find_run.h"

namespace kpe::cli {
namespace {

struct FindOptions {
  FindRequest request;
  std::string device = "auto";
  std::string profile = "paper";
  CriterionOptions criterion;
  int64_t memory_mb = 256;
  int64_t limit = 0;
  bool json = false;
  bool no_index = false;
};

}  // namespace

void add_find_command(CLI::App& app) {
  auto o = std::make_shared<FindOptions>();
  CLI::App* sub = app.add_subcommand("find", "Find where a query holds: sequences and frame spans, with amplitude");
  sub->add_option("input", o->request.input.input, "KP file or motion corpus .h5 (a corpus is extracted on the fly)")
      ->required()
      ->check(input_file());
  sub->add_option("query", o->request.query,
                  "a KPG prompt (\"left wrist moves upwards twice\", \"A then B\", \"A. Simultaneously, B\") or "
                  "phrase names with a sign joined by '&' (\"pp:left_wrist:ud+ & lap:left_arm-\")")
      ->required();
  add_criterion_options(sub, o->criterion, Criterion::amplitude);
  sub->add_option("--min-run", o->request.settings.min_run, "frames a run must last to count (default 5)");
  sub->add_flag("--json", o->json, "a JSON list of {name, first, last, seconds: [start, end], amplitude}");
  sub->add_option("--limit", o->limit, "at most N matches, the first ones (default: all)")->check(between(1, INT64_MAX));
  sub->add_flag("--no-index", o->no_index, "scan the input; neither read nor write its run index");
  add_memory_option(sub, o->memory_mb);
  sub->add_option("--device", o->device, "corpus input: cpu, vulkan, vulkan:N or auto (default)");
  sub->add_option("--profile", o->profile, "corpus input: paper (default) or official phrase definitions")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threshold", o->request.input.threshold, "corpus input: class threshold (default: the profile's)")
      ->check(non_negative());
  sub->callback([o] {
    FindRequest& r = o->request;
    r.input.device = o->device;
    r.input.profile = profile_from_id(o->profile);
    r.input.memory_budget = o->memory_mb << 20;
    r.settings = criterion_settings(o->criterion, r.settings.min_run);
    if (o->limit > 0) r.limit = o->limit;
    r.use_index = !o->no_index;
    const FindResult result = run_find(r);
    if (!result.note.empty()) std::fprintf(stderr, "%s\n", result.note.c_str());
    const std::string out = o->json ? find_json(result) : find_text(result);
    std::fwrite(out.data(), 1, out.size(), stdout);
  });
}

}  // namespace kpe::cli
