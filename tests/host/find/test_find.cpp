// kpe find (host/find/) against a frame-level scan of the same query
// (tests/support/query_scan.h) over the same frames, on a KP file with
// random-ish classes and indicators and on a small corpus extracted here,
// under each criterion, from the run index and by a scan; the index reused,
// rebuilt when the input changes or the index is damaged; a KP file
// without indicators falls back to sign.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/kp/extract_cpu.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/phrase_query.h"
#include "engine/kpg/prompt.h"
#include "engine/motion/motion.h"
#include "engine/motion/synthetic_motion.h"
#include "host/find/find_run.h"
#include "host/find/run_index.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/kp_file.h"
#include "tests/host/find/find_test_support.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;

using namespace find_test;

// Query texts of every form over columns of every type, with the queries
// they mean: KPG prompts, and conjunctions of three phrase names.
std::vector<std::pair<std::string, PhraseQuery>> queries(uint32_t seed, int count) {
  std::mt19937 rng(seed);
  const auto clause = [&] { return Clause{static_cast<int>(rng() % kNumPhrases), rng() % 2 ? 1 : -1}; };
  std::vector<std::pair<std::string, PhraseQuery>> out;
  for (int i = 0; i < count; ++i) {
    const int form = i % 6;
    if (form == 5) {
      const Clause a = clause(), b = clause(), c{a.column, a.sign};  // a third sharing a's column
      const std::string text = clause_name(a, paper()) + " & " + clause_name(b, paper()) + " & " + clause_name(c, paper());
      out.push_back({text, {PromptCategory::simultaneous, {a, b, c}, 1}});
      continue;
    }
    const Prompt p{static_cast<PromptCategory>(form), clause(), clause(), form == 1 ? 2 + i % 2 : 1};
    out.push_back({prompt_text(p, paper()), query_of(p)});
  }
  return out;
}

FindResult find(const std::string& input, const std::string& query, const CriterionSettings& s, bool index,
                int64_t limit = INT64_MAX) {
  FindRequest r;
  r.input.input = input;
  r.input.device = "cpu";
  r.input.memory_budget = 64 << 10;  // pieces of a few dozen frames: runs cross them
  r.query = query;
  r.settings = s;
  r.use_index = index;
  r.limit = limit;
  return run_find(r);
}

CriterionSettings settings(Criterion c, int min_run = 5) {
  CriterionSettings s;
  s.criterion = c;
  s.min_run = min_run;
  return s;
}

TEST(Find, KpFileAgainstAFrameScan) {
  const TempDir dir;
  const std::string path = dir.file("kp.h5");
  const Frames frames = random_frames({200, 7, 500, 90}, 3);
  write_kp_file(path, frames, true);
  int matched = 0;
  for (Criterion c : {Criterion::sign, Criterion::amplitude, Criterion::adaptive})
    for (int min_run : {5, 2})
      for (const auto& [text, q] : queries(static_cast<uint32_t>(min_run) * 10 + static_cast<int>(c), 18)) {
        const CriterionSettings s = settings(c, min_run);
        const std::vector<FindMatch> expected = brute_force(frames, q, s);
        const std::string what = std::string(criterion_id(c)) + " m=" + std::to_string(min_run) + " '" + text + "'";
        expect_same(find(path, text, s, true).matches, expected, what + " (index)");
        expect_same(find(path, text, s, false).matches, expected, what + " (scan)");
        matched += !expected.empty();
      }
  EXPECT_GT(matched, 40);  // most queries hold somewhere: the comparison has content
  // A relation's margin set by --min-amplitude: answered by a scan.
  CriterionSettings s = settings(Criterion::amplitude);
  parse_min_amplitude("prpp=0.05", s);
  parse_min_amplitude("pp=0.02", s);
  for (const auto& [text, q] : queries(99, 12)) expect_same(find(path, text, s, true).matches, brute_force(frames, q, s), text);
}

TEST(Find, Limit) {
  const TempDir dir;
  const std::string path = dir.file("kp.h5");
  const Frames frames = random_frames({400, 400}, 5);
  write_kp_file(path, frames, true);
  const std::string text = "gvp:ud+";
  const PhraseQuery q = parse_query(text, PromptParser(paper()));
  const CriterionSettings s = settings(Criterion::sign);
  const std::vector<FindMatch> all = brute_force(frames, q, s);
  ASSERT_GT(all.size(), 4u);
  for (int64_t limit : {1, 3})
    for (bool index : {true, false}) expect_same(find(path, text, s, index, limit).matches, brute_force(frames, q, s, limit), text);
}

TEST(Find, TheIndexIsReusedAndRebuiltWhenTheInputChanges) {
  const TempDir dir;
  const std::string path = dir.file("kp.h5");
  const std::string query = "left wrist moves upwards";
  const PhraseQuery q = parse_query(query, PromptParser(paper()));
  const CriterionSettings s = settings(Criterion::amplitude);
  write_kp_file(path, random_frames({500}, 1), true);
  const FindResult first = find(path, query, s, true);
  EXPECT_TRUE(first.index_built);
  EXPECT_EQ(first.index_path, path + ".kpindex");
  EXPECT_TRUE(std::filesystem::exists(path + ".kpindex"));
  EXPECT_FALSE(find(path, query, s, true).index_built);
  // Other content under the same name: the index is stale.
  const Frames other = random_frames({200, 300}, 2);
  write_kp_file(path, other, true);
  const FindResult again = find(path, query, s, true);
  EXPECT_TRUE(again.index_built);
  expect_same(again.matches, brute_force(other, q, s), "after the change");
  // A damaged index is rebuilt: a byte changed inside the records of the
  // list a query reads (column 0's, the first records), or in the footer.
  const std::string first_column = clause_name({0, 1}, paper());
  const CriterionSettings sign = settings(Criterion::sign);
  const PhraseQuery q0 = parse_query(first_column, PromptParser(paper()));
  ASSERT_FALSE(brute_force(other, q0, settings(Criterion::sign, kIndexMinRun)).empty());
  const auto damage = [&](std::streamoff at) {
    std::fstream f(path + ".kpindex", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(at, at < 0 ? std::ios::end : std::ios::beg);
    f.write("\x7f\x7f\x7f\x7f", 4);
  };
  EXPECT_FALSE(find(path, first_column, sign, true).index_built);
  damage(180);
  const FindResult repaired = find(path, first_column, sign, true);
  EXPECT_TRUE(repaired.index_built);
  expect_same(repaired.matches, brute_force(other, q0, sign), "after the damage");
  damage(-20);
  EXPECT_TRUE(find(path, query, s, true).index_built);
  // A truncated one too.
  std::filesystem::resize_file(path + ".kpindex", 100);
  EXPECT_TRUE(find(path, query, s, true).index_built);
  EXPECT_FALSE(find(path, query, s, true).index_built);
}

// A folder that cannot be written (here one that does not exist, as root
// writes into any folder that does): the cache, named by the input's path.
TEST(Find, TheCacheNamesTheIndexByThePath) {
  const TempDir dir;
  ::setenv("XDG_CACHE_HOME", dir.file("cache").c_str(), 1);
  const std::string a = run_index_path("/no-such-folder/one/kp.h5"), b = run_index_path("/no-such-folder/two/kp.h5");
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(a.rfind(dir.file("cache/kpe/"), 0), 0u) << a;
  EXPECT_TRUE(a.ends_with("-kp.h5.kpindex")) << a;
  EXPECT_NE(a, b);
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("cache/kpe")));
  EXPECT_EQ(run_index_path(dir.file("kp.h5")), dir.file("kp.h5") + ".kpindex");
}

// Root writes into any folder, so as root the query runs in a child that
// has dropped to the unprivileged user 65534 (nobody), for whom the folder
// is read-only as for any user.
TEST(Find, AnUnwritableFolderPutsTheIndexInTheCache) {
  const TempDir dir;
  namespace fs = std::filesystem;
  using fs::perms;
  fs::create_directory(dir.file("ro"));
  fs::create_directory(dir.file("cache"));
  const std::string path = dir.file("ro/kp.h5");
  write_kp_file(path, random_frames({100}, 4), true);
  const perms read_only = perms::owner_read | perms::owner_exec | perms::group_read | perms::group_exec |
                          perms::others_read | perms::others_exec;
  fs::permissions(dir.path(), read_only | perms::owner_write);
  fs::permissions(dir.file("ro"), read_only);
  fs::permissions(path, perms::owner_read | perms::group_read | perms::others_read);
  fs::permissions(dir.file("cache"), perms::all);
  ::setenv("XDG_CACHE_HOME", dir.file("cache").c_str(), 1);
  const auto index_in_cache = [&] {
    const FindResult r = find(path, "gvp:ud+", settings(Criterion::sign), true);
    return r.index_path.rfind(dir.file("cache/kpe/"), 0) == 0;
  };
  if (::geteuid() != 0) {
    EXPECT_TRUE(index_in_cache());
  } else {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const bool dropped = ::setgid(65534) == 0 && ::setuid(65534) == 0;
      ::_exit(!dropped ? 2 : index_in_cache() ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the index was not put in the cache; 2: could not drop to user 65534";
  }
  fs::permissions(dir.file("ro"), perms::owner_all);
  fs::permissions(dir.path(), perms::owner_all);
  ::unsetenv("XDG_CACHE_HOME");
}

TEST(Find, WithoutIndicatorsTheSignJudges) {
  const TempDir dir;
  const std::string path = dir.file("kp.h5");
  const Frames frames = random_frames({300}, 8);
  write_kp_file(path, frames, false);
  for (const auto& [text, q] : queries(17, 12)) {
    const FindResult r = find(path, text, settings(Criterion::amplitude), true);
    EXPECT_EQ(r.criterion, Criterion::sign);
    EXPECT_NE(r.note.find("has no /indicators"), std::string::npos) << r.note;
    std::vector<FindMatch> expected = brute_force(frames, q, settings(Criterion::sign));
    for (FindMatch& m : expected) m.amplitude = 0.0;  // no indicators, no amplitude
    expect_same(r.matches, expected, text);
  }
}

// A corpus: extracted here on the CPU, heights from its joints.
TEST(Find, CorpusAgainstAFrameScan) {
  const TempDir dir;
  const std::string path = dir.file("corpus.h5");
  CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kNumJoints;
  Frames frames;
  ThreadPool pool(2);
  CpuExtractor extractor({Profile::paper, kThreshold, {}}, pool);
  for (int64_t T : {200, 60, 333}) {
    std::vector<float> walk = synthetic_walk(T, static_cast<uint64_t>(T));
    // A smaller body for one, so that its minimums differ.
    if (T == 60)
      for (float& x : walk) x *= 0.6f;
    data.joints.insert(data.joints.end(), walk.begin(), walk.end());
    data.offsets.push_back(data.offsets.back() + T);
    data.names.push_back("walk " + std::to_string(T));
    MotionBatch one;
    one.append(data.names.back(), walk);
    frames.names.push_back(data.names.back());
    frames.kp.emplace_back(T * kNumPhrases);
    frames.indicators.emplace_back(T * kNumPhrases);
    extractor.extract(view_of(one), {frames.kp.back().data(), frames.indicators.back().data()});
    frames.heights.push_back(standing_height(walk.data(), T));
  }
  write_corpus(path, data, false);
  ASSERT_LT(frames.heights[1], 0.7 * frames.heights[0]);
  int matched = 0;
  for (Criterion c : {Criterion::sign, Criterion::amplitude, Criterion::adaptive})
    for (const auto& [text, q] : queries(40 + static_cast<int>(c), 18)) {
      const std::vector<FindMatch> expected = brute_force(frames, q, settings(c));
      const std::string what = std::string(criterion_id(c)) + " '" + text + "'";
      expect_same(find(path, text, settings(c), true).matches, expected, what + " (index)");
      expect_same(find(path, text, settings(c), false).matches, expected, what + " (scan)");
      matched += !expected.empty();
    }
  // Walkers swing their limbs: some of the random queries hold.
  EXPECT_GT(matched, 3);
  // Queries the walk surely answers.
  EXPECT_FALSE(find(path, "the person moves forwards", settings(Criterion::amplitude), true).matches.empty());
}

TEST(Find, Refusals) {
  const TempDir dir;
  const std::string path = dir.file("kp.h5");
  write_kp_file(path, random_frames({50}, 1), true);
  const auto refusal = [&](const std::string& input, const std::string& query, CriterionSettings s) {
    return kpe_test::error_of([&] { find(input, query, s, true); });
  };
  EXPECT_EQ(refusal(path, "left wrist flies", settings(Criterion::sign)),
            "not a query: 'left wrist flies' (a KPG prompt, or phrase names such as pp:left_wrist:ud+ joined by '&')");
  EXPECT_EQ(refusal(path, "gvp:ud+", settings(Criterion::sign, 0)), "--min-run 0: must be at least 1");
  const std::string corpus = dir.file("c.h5");
  write_corpus(corpus, kpe_test::kp17_corpus({10}), false);
  EXPECT_NE(refusal(dir.file("none.h5"), "gvp:ud+", settings(Criterion::sign)).find("none.h5"), std::string::npos);
  // Nothing written for refused queries.
  EXPECT_FALSE(std::filesystem::exists(dir.file("none.h5.kpindex")));
}

}  // namespace
}  // namespace kpe
