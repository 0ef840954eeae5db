// kpe.kpg: the KPG prompts and the evaluation of in-memory motions, with
// the rules and report of `kpe kpg eval`.
#include <chrono>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/kpg/prompt_generation.h"
#include "engine/kpg/prompt_parser.h"
#include "host/kpg/kpg_eval_run.h"
#include "host/kpg/kpg_report.h"
#include "host/python/bindings.h"
#include "host/python/motion_input.h"

namespace kpe::python {
namespace {

constexpr const char* kEvaluate = "kpe.kpg.evaluate";

py::list prompts(uint64_t seed, std::optional<int> pairs, const std::string& wording) {
  if (wording != "release" && wording != "fixed")
    throw Error("kpe.kpg.prompts: wording '" + wording + "' (expected release or fixed)");
  PromptGenerationOptions g{.seed = seed};
  if (pairs) g.sequence_pairs = g.simultaneous_pairs = *pairs;
  py::list out;
  for (const Prompt& p : generate_prompts(g))
    out.append(prompt_text(p, Catalog::get(Profile::paper), wording == "fixed" ? FlipWording::fixed : FlipWording::release));
  return out;
}

py::dict clause_dict(const Clause& c, const Catalog& catalog) {
  py::dict d;
  d["column"] = c.column;
  d["sign"] = c.sign;
  d["phrase"] = catalog[c.column].id();
  d["text"] = catalog[c.column].text(c.sign);
  return d;
}

py::dict parse(const std::string& line, const std::string& profile) {
  const Catalog& catalog = Catalog::get(profile_from_id(profile));
  const Prompt p = PromptParser(catalog).parse(line);
  py::dict d;
  d["category"] = std::string(category_id(p.category));
  d["first"] = clause_dict(p.first, catalog);
  d["second"] = p.is_pair() ? py::object(clause_dict(p.second, catalog)) : py::object(py::none());
  d["repetitions"] = p.repetitions;
  return d;
}

// The JSON report of `kpe kpg eval` for motions and their prompts (the
// package parses it into a dict).
std::string evaluate(const py::object& motions, const std::vector<std::string>& prompt_texts, const py::object& offsets,
                     const py::object& names, const std::string& skeleton, const py::object& fps, const std::string& up_axis,
                     const std::string& units, const std::string& profile, std::optional<double> threshold,
                     const std::string& device, int min_run, std::optional<int> threads, const std::string& criterion,
                     const std::vector<std::string>& min_amplitude) {
  const auto t0 = std::chrono::steady_clock::now();
  if (min_run < 1) throw Error(std::string(kEvaluate) + ": min_run " + std::to_string(min_run) + " must be at least 1");
  CriterionSettings criteria;
  try {
    criteria.criterion = criterion_from_id(criterion);
    for (const std::string& m : min_amplitude) parse_min_amplitude(m, criteria);
  } catch (const InputError& e) {
    throw Error(std::string(kEvaluate) + ": " + e.what());
  }
  criteria.min_run = min_run;
  const MotionInput input = motion_input(motions, offsets, py::none(), names, {skeleton, fps, up_axis, units}, kEvaluate);
  if (static_cast<int64_t>(prompt_texts.size()) != input.sequences())
    throw InputError(std::string(kEvaluate) + ": " + std::to_string(prompt_texts.size()) + " prompts for " +
                     std::to_string(input.sequences()) + " motions (one prompt per motion)");
  const ExtractSettings settings = extract_settings(*input.skeleton, profile, threshold);
  const Catalog& catalog = Catalog::get(settings.profile);
  std::optional<ThreadPool> own_pool;
  ThreadPool& pool = pool_for(threads, own_pool, kEvaluate);
  py::gil_scoped_release release;
  const PromptParser parser(catalog);
  std::vector<Prompt> targets;
  for (int64_t n = 0; n < input.sequences(); ++n) {
    try {
      targets.push_back(parser.parse(prompt_texts[n]));
    } catch (const InputError& e) {
      throw InputError(std::string(kEvaluate) + ": sequence " + shown_text(input.names[n]) + ": " + e.what());
    }
  }
  std::vector<int8_t> kp(static_cast<size_t>(input.kp_frames()) * kNumPhrases);
  std::vector<float> indicators(kp.size());
  KpgEvalResult result;
  // Each body's standing height from its first KP-form frames, as kpg eval measures it.
  std::vector<double> heights(static_cast<size_t>(input.sequences()));
  const auto measure = [&](const MotionView& view) {
    for (int64_t n = 0; n < input.sequences(); ++n)
      heights[n] = standing_height(view.joints + view.offsets[n] * kNumJoints * 3, view.offsets[n + 1] - view.offsets[n]);
  };
  result.device = extract_input(input, settings, device, pool, kp.data(), indicators.data(), kEvaluate, measure);
  const SampleScoring scoring{criteria, settings.threshold};
  result.min_run = min_run;
  result.criterion = criteria.criterion;
  result.frames = input.kp_frames();
  result.samples.resize(input.sequences());
  pool.parallel_for(input.sequences(), 64, [&](int64_t begin, int64_t end) {
    for (int64_t n = begin; n < end; ++n) {
      const KpSequence seq{kp.data() + input.kp_offsets[n] * kNumPhrases, input.kp_offsets[n + 1] - input.kp_offsets[n]};
      result.samples[n] = score_motion(input.names[n], prompt_texts[n], targets[n], seq,
                                       indicators.data() + input.kp_offsets[n] * kNumPhrases, heights[n], catalog,
                                       settings.available, scoring);
    }
  });
  check_replications(kEvaluate, result.samples);
  score_result(result, catalog);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return kpg_report_json(result);
}

}  // namespace

void bind_kpg(py::module_& kpg) {
  using namespace py::literals;
  kpg.def("prompts", &prompts, py::kw_only(), "seed"_a = 0, "pairs"_a = py::none(), "wording"_a = "release",
          R"doc(The KPG prompts generated from the catalog, one string each, as
`kpe kpg prompts` writes them: seed of the sampled pair blocks, pairs per
pair block (None: 391 sequence and 390 simultaneous, as released), wording
"release" (exactly kpg.txt) or "fixed".)doc");
  kpg.def("parse", &parse, "line"_a, py::kw_only(), "profile"_a = "paper",
          R"doc(A KPG prompt as a dict: category (single, repeat, flip, sequence,
simultaneous), first and second (None unless a pair) clauses {column, sign,
phrase, text}, repetitions. kpe.InputError for a line that is no prompt.)doc");
  kpg.def("_evaluate", &evaluate, "motions"_a, "prompts"_a, "offsets"_a, "names"_a, "skeleton"_a, "fps"_a,
          "up_axis"_a, "units"_a, "profile"_a, "threshold"_a, "device"_a, "min_run"_a, "threads"_a, "criterion"_a, "min_amplitude"_a);
}

}  // namespace kpe::python
