#include "host/kpg/kpg_eval_run.h"

#include <chrono>
#include <map>
#include <memory>

#include "engine/base/error.h"
#include "engine/kpg/activity.h"
#include "engine/kpg/prompt_eval.h"
#include "engine/kpg/prompt_parser.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/pipeline/batch_plan.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

// Bytes per KP-form frame held at once: joints in, classes out.
constexpr int64_t kBytesPerFrame = kNumJoints * 3 * sizeof(float) + kNumPhrases;

struct MotionPrompts {
  std::vector<std::string> texts;
  std::vector<Prompt> targets;
};

int64_t line_number(const std::string& name) {
  const std::string digits = name.substr(name.find('/') == std::string::npos ? 0 : name.find('/') + 1);
  if (digits.empty() || digits.size() > 12 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoll(digits);
}

// A score over part of the benchmark, or with prompts counted twice, would
// not be the benchmark's: every replication holds each line exactly once.
void check_one_motion_per_line(const CorpusReader& reader, const std::string& prompts,
                               const std::map<int, std::vector<int>>& motions_per_line) {
  for (const auto& [rep, counts] : motions_per_line)
    for (size_t line = 0; line < counts.size(); ++line)
      if (counts[line] != 1)
        throw InputError(reader.path() + ": " + (rep >= 0 ? "replication " + std::to_string(rep) + " has " : "has ") +
                         std::to_string(counts[line]) + " motions for line " + std::to_string(line) + " of " +
                         prompts + " (one per line expected)");
}

MotionPrompts prompts_of(const CorpusReader& reader, const KpgEvalRequest& request, const PromptParser& parser) {
  MotionPrompts out;
  const std::vector<std::string>& names = reader.names();
  if (request.prompts.empty()) {
    if (reader.texts().empty())
      throw InputError(reader.path() + ": no /texts to take prompts from (give --prompts with line numbers in /names)");
    out.texts = reader.texts();
  } else {
    const std::vector<std::string> lines = read_prompt_lines(request.prompts);
    std::map<int, std::vector<int>> motions_per_line;  // by replication
    for (const std::string& name : names) {
      const int64_t line = line_number(name);
      if (line < 0 || line >= static_cast<int64_t>(lines.size()))
        throw InputError(reader.path() + ": sequence '" + name + "': not a line number of " + request.prompts +
                         " (0.." + std::to_string(static_cast<int64_t>(lines.size()) - 1) + ")");
      out.texts.push_back(lines[line]);
      std::vector<int>& count = motions_per_line[replication_of(name)];
      count.resize(lines.size());
      ++count[line];
    }
    check_one_motion_per_line(reader, request.prompts, motions_per_line);
  }
  for (size_t n = 0; n < out.texts.size(); ++n) {
    try {
      out.targets.push_back(parser.parse(out.texts[n]));
    } catch (const InputError& e) {
      throw InputError(reader.path() + ": sequence '" + names[n] + "': " + e.what());
    }
  }
  return out;
}

bool evaluable(const Prompt& p, const std::vector<uint8_t>& available) {
  return available[p.first.column] && (!p.is_pair() || available[p.second.column]);
}

}  // namespace

void check_replications(const std::string& context, const std::vector<KpgSample>& samples) {
  if (samples.empty()) return;
  const bool first = samples.front().replication >= 0;
  for (const KpgSample& s : samples)
    if ((s.replication >= 0) != first)
      throw InputError(context + ": sequence '" + s.name + "': " +
                       (first ? "not named rep{r}/... like the sequences before it"
                              : "named rep{r}/... but the sequences before it are not"));
}

KpgSample score_motion(const std::string& name, const std::string& prompt, const Prompt& target,
                       const KpSequence& seq, const Catalog& catalog, const std::vector<uint8_t>& available,
                       int min_run) {
  KpgSample s;
  s.name = name;
  s.prompt = prompt;
  s.target = target;
  s.replication = replication_of(name);
  s.activity = motion_activity(seq, catalog, available, min_run);
  if (!evaluable(target, available)) return s;
  s.frames = evaluate_prompt(target, seq, min_run);
  s.hit = s.frames.has_value();
  return s;
}

KpgEvalResult run_kpg_eval(const KpgEvalRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  if (request.min_run < 1) throw Error("--min-run " + std::to_string(request.min_run) + ": must be at least 1");
  CorpusReader reader = CorpusReader::open(request.motions);
  const Catalog& catalog = Catalog::get(request.profile);
  const PromptParser parser(catalog);
  const MotionPrompts prompts = prompts_of(reader, request, parser);
  ExtractSettings settings{request.profile, request.threshold.value_or(default_threshold(request.profile)),
                           phrase_availability(reader.skeleton(), catalog)};
  ThreadPool pool(request.threads);
  std::unique_ptr<Extractor> extractor = make_extractor(request.device, settings, pool);

  KpgEvalResult result;
  result.device = extractor->device_name();
  result.min_run = request.min_run;
  result.samples.resize(reader.sequences());
  MotionBatch batch;
  std::vector<int8_t> kp;
  Progress progress("kpg eval", reader.sequences(), request.quiet);
  for (const SequenceRange& range : plan_batches(reader.kp_lengths(), request.memory_budget / kBytesPerFrame)) {
    reader.read_into(range.first, range.count, batch, pool);
    kp.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
    extractor->extract(view_of(batch), {kp.data(), nullptr});
    auto score = [&](int64_t i) {
      const int64_t n = range.first + i;
      const KpSequence seq{kp.data() + batch.offsets[i] * kNumPhrases, batch.offsets[i + 1] - batch.offsets[i]};
      result.samples[n] = score_motion(reader.names()[n], prompts.texts[n], prompts.targets[n], seq, catalog,
                                       settings.available, request.min_run);
    };
    pool.parallel_for(range.count, 64, [&](int64_t begin, int64_t end) {
      for (int64_t i = begin; i < end; ++i) score(i);
    });
    result.frames += batch.frames();
    progress.advance(range.count);
  }
  progress.finish();
  check_replications(reader.path(), result.samples);
  result.score = score_samples(result.samples, catalog);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace kpe
