#include "host/kpg/kpg_eval_run.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/kp/phrase_availability.h"
#include "engine/kpg/prompt_eval.h"
#include "engine/kpg/prompt_parser.h"
#include "host/extract/extractor_factory.h"
#include "host/extract/sequence_height.h"
#include "host/hdf5/corpus_file.h"
#include "host/pipeline/batch_plan.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

struct MotionPrompts {
  std::vector<std::string> texts;
  std::vector<Prompt> targets;
};

int64_t line_number(const std::string& name) {
  const std::string digits = name.substr(name.find('/') == std::string::npos ? 0 : name.find('/') + 1);
  if (digits.empty() || digits.size() > 12 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoll(digits);
}

// A motion's place in the benchmark: its replication (-1 without) and the
// prompt-file line it answers.
struct MotionLine {
  int replication;
  int64_t line;
  bool operator<(const MotionLine& o) const {
    return replication != o.replication ? replication < o.replication : line < o.line;
  }
};

// A score over part of the benchmark, or with prompts counted twice, would
// not be the benchmark's: every replication holds each line exactly once.
// Checked on the motions sorted by replication and line, in memory that
// grows with the corpus, not with the prompt file (a table of lines per
// replication would cost millions of entries each for a file of empty lines).
void check_one_motion_per_line(const CorpusReader& reader, const std::string& prompts,
                               std::vector<MotionLine> motions, int64_t lines) {
  std::sort(motions.begin(), motions.end());
  const auto fail = [&](int rep, int64_t count, int64_t line) {
    throw InputError(reader.path() + ": " + (rep >= 0 ? "replication " + std::to_string(rep) + " has " : "has ") +
                     std::to_string(count) + " motions for line " + std::to_string(line) + " of " + prompts +
                     " (one per line expected)");
  };
  for (size_t i = 0; i < motions.size();) {
    const int rep = motions[i].replication;
    int64_t expected = 0;  // the next line the replication must hold
    for (; i < motions.size() && motions[i].replication == rep; ++expected) {
      if (motions[i].line != expected) fail(rep, 0, expected);
      size_t same = i;
      while (same < motions.size() && motions[same].replication == rep && motions[same].line == expected) ++same;
      if (same - i != 1) fail(rep, static_cast<int64_t>(same - i), expected);
      i = same;
    }
    if (expected < lines) fail(rep, 0, expected);
  }
}

MotionPrompts prompts_of(const CorpusReader& reader, const KpgEvalRequest& request, const PromptParser& parser) {
  MotionPrompts out;
  const std::vector<std::string>& names = reader.names();
  if (request.prompts.empty()) {
    if (reader.texts().empty())
      throw InputError(reader.path() + ": no /texts to take prompts from (give --prompts with line numbers in /names)");
    out.texts = reader.texts();
    for (size_t n = 0; n < out.texts.size(); ++n) {
      try {
        out.targets.push_back(parser.parse(out.texts[n]));
      } catch (const InputError& e) {
        throw InputError(reader.path() + ": sequence " + shown_text(names[n]) + ": " + e.what());
      }
    }
    return out;
  }
  const std::string text = read_prompt_text(request.prompts);
  const int64_t lines = count_prompt_lines(text);
  std::vector<MotionLine> motions;
  motions.reserve(names.size());
  for (const std::string& name : names) {
    const int64_t line = line_number(name);
    if (line < 0 || line >= lines)
      throw InputError(reader.path() + ": sequence " + shown_text(name) + ": not a line number of " + request.prompts +
                       " (0.." + std::to_string(lines - 1) + ")");
    motions.push_back({replication_of(name), line});
  }
  check_one_motion_per_line(reader, request.prompts, motions, lines);
  // Each line the corpus answers is held and parsed once, however many
  // replications answer it.
  std::vector<int64_t> wanted;
  for (const MotionLine& m : motions) wanted.push_back(m.line);
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  const std::vector<std::string> wanted_texts = prompt_lines_at(text, wanted);
  std::vector<Prompt> wanted_targets(wanted.size());
  std::vector<std::string> problems(wanted.size());  // why a line does not parse
  for (size_t k = 0; k < wanted.size(); ++k) {
    try {
      wanted_targets[k] = parser.parse(wanted_texts[k]);
    } catch (const InputError& e) {
      problems[k] = e.what();
    }
  }
  for (size_t n = 0; n < names.size(); ++n) {
    const auto k = static_cast<size_t>(std::lower_bound(wanted.begin(), wanted.end(), motions[n].line) - wanted.begin());
    if (!problems[k].empty())
      throw InputError(reader.path() + ": sequence " + shown_text(names[n]) + ": " + problems[k]);
    out.texts.push_back(wanted_texts[k]);
    out.targets.push_back(wanted_targets[k]);
  }
  return out;
}

}  // namespace

void score_result(KpgEvalResult& result, const Catalog& catalog) {
  result.score = score_samples(result.samples, catalog);
  result.sign_score = score_samples(result.samples, catalog, &KpgSample::hit_sign);
  result.amplitude_score = score_samples(result.samples, catalog, &KpgSample::hit_amplitude);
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

  // Per KP frame: its source frames, KP-form joints and classes. Sequences
  // longer than a batch are split, as in extract; the scorer of the one
  // that goes on in the next batch is carried there.
  const int64_t memory = batch_memory(request.memory_budget, reader.chunk_cache_bytes());
  const int64_t budget =
      frames_per_batch(static_cast<double>(memory),
                       reader.read_bytes_per_kp_frame() + kNumPhrases * (1 + static_cast<int64_t>(sizeof(float))),
                       reader.kp_lengths());
  SampleScoring scoring{{request.criterion, request.min_run, request.min_amplitude}, settings.threshold};

  KpgEvalResult result;
  result.device = extractor->device_name();
  result.min_run = request.min_run;
  result.criterion = request.criterion;
  result.samples.resize(reader.sequences());
  MotionBatch batch;
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  std::optional<MotionScorer> carried;
  Progress progress("kpg eval", reader.sequences(), request.quiet, "motions");
  for (const SequenceRange& range : plan_split_batches(reader.kp_lengths(), budget)) {
    reader.read_into(range, batch, pool);
    kp.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
    indicators.resize(kp.size());
    extractor->extract(view_of(batch), {kp.data(), indicators.data()});
    const std::vector<SequencePiece> pieces = sequence_pieces(range, reader.kp_lengths());
    const int8_t* own = kp.data() + range.halo_before() * kNumPhrases;
    const float* own_indicators = indicators.data() + range.halo_before() * kNumPhrases;
    const float* own_joints = batch.joints.data() + range.halo_before() * kNumJoints * 3;
    // Only the batch's last sequence can start here with fewer frames than
    // its height is measured on; its height is taken before the parallel
    // loop, which must not read the corpus.
    std::optional<double> last_height;
    if (const SequencePiece& p = pieces.back(); p.first_frame == 0 && !p.last)
      last_height = sequence_height(reader, p.sequence, own_joints + p.row * kNumJoints * 3, p.frames);
    std::vector<std::optional<MotionScorer>> scorers(pieces.size());
    if (range.split_before) scorers.front() = std::move(carried);
    pool.parallel_for(static_cast<int64_t>(pieces.size()), 64, [&](int64_t begin, int64_t end) {
      for (int64_t i = begin; i < end; ++i) {
        const SequencePiece& p = pieces[i];
        std::optional<MotionScorer>& scorer = scorers[i];
        // A scorer starts on its sequence's first piece, which holds the
        // frames its height is measured on.
        if (!scorer) {
          const bool alone = last_height && i + 1 == static_cast<int64_t>(pieces.size());
          scorer.emplace(prompts.targets[p.sequence], catalog, settings.available, scoring,
                         alone ? *last_height : standing_height(own_joints + p.row * kNumJoints * 3, p.frames));
        }
        scorer->add({own + p.row * kNumPhrases, p.frames}, own_indicators + p.row * kNumPhrases, p.first_frame);
        if (p.last)
          result.samples[p.sequence] = scorer->finish(reader.names()[p.sequence], prompts.texts[p.sequence],
                                                      reader.kp_lengths()[p.sequence]);
      }
    });
    if (range.split_after) carried = std::move(scorers.back());
    result.frames += range.frames;
    progress.advance(range.count - (range.split_after ? 1 : 0));
  }
  progress.finish();
  check_replications(reader.path(), result.samples);
  score_result(result, catalog);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace kpe
