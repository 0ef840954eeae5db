// KPG prompts: text forms, generated blocks against the released kpg.txt
// (skipped without ../shared), parsing of every released line, round trips
// and refusals.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "engine/base/error.h"
#include "engine/kpg/prompt_generation.h"
#include "engine/kpg/prompt_parser.h"
#include "tests/support/engine_test_support.h"

namespace kpe {
namespace {

const Catalog& paper() { return Catalog::get(Profile::paper); }

std::vector<std::string> released_lines() {
  const auto path = kpe_test::reference_dir() / "kpg.txt";
  if (!std::filesystem::exists(path)) return {};
  return kpe_test::read_lines(path);
}

TEST(KpgPrompts, HandPinnedTexts) {
  const Catalog& c = paper();
  // Columns: 2 pp left wrist ud, 34 pdp left wrist - right wrist, 117 prpp
  // left wrist / right wrist ud, 381 lap left arm, 390 gvp fb.
  EXPECT_EQ(prompt_text({PromptCategory::single, {2, -1}, {}, 1}, c), "left wrist moves downwards");
  EXPECT_EQ(prompt_text({PromptCategory::repeat, {381, 1}, {}, 3}, c), "left arm unbends three times");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {2, 1}, {}, 1}, c), "left wrist moves upwards then downwards");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {381, -1}, {}, 1}, c), "left arm bends then unbends");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {390, 1}, {}, 1}, c), "the person moves forwards then backwards");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {117, 1}, {}, 1}, c), "left wrist is above right wrist, then below right wrist");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {34, 1}, {}, 1}, c),
            "left wrist moves away from right wrist then towards right wrist");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {34, -1}, {}, 1}, c), "left wrist moves towards right wrist then away from");
  EXPECT_EQ(prompt_text({PromptCategory::flip, {34, -1}, {}, 1}, c, FlipWording::fixed),
            "left wrist moves towards right wrist then away from right wrist");
  EXPECT_EQ(prompt_text({PromptCategory::sequence, {2, 1}, {389, -1}, 1}, c),
            "left wrist moves upwards then the person moves leftwards");
  EXPECT_EQ(prompt_text({PromptCategory::simultaneous, {381, -1}, {117, -1}, 1}, c),
            "left arm bends. Simultaneously, left wrist is below right wrist");
}

TEST(KpgPrompts, BlockSizes) {
  EXPECT_EQ(single_prompts().size(), 252u);
  EXPECT_EQ(repeat_prompts().size(), 492u);
  EXPECT_EQ(flip_prompts().size(), 784u);
  const std::vector<Prompt> all = generate_prompts({});
  EXPECT_EQ(all.size(), 7776u);
}

TEST(KpgPrompts, GeneratedBlocksEqualRelease) {
  const std::vector<std::string> lines = released_lines();
  if (lines.empty()) GTEST_SKIP() << "no kpg.txt";
  ASSERT_EQ(lines.size(), 7776u);
  const std::vector<Prompt> all = generate_prompts({});
  for (size_t i = 0; i < 1528; ++i) ASSERT_EQ(prompt_text(all[i], paper()), lines[i]) << "line " << i + 1;
}

TEST(KpgPrompts, EveryReleasedLineParsesAndRoundTrips) {
  const std::vector<std::string> lines = released_lines();
  if (lines.empty()) GTEST_SKIP() << "no kpg.txt";
  const PromptParser parser(paper());
  const std::vector<Prompt> generated = generate_prompts({});
  std::map<PromptCategory, int> per_category;
  std::set<std::pair<int, int>> sequence_pairs, simultaneous_pairs;
  std::vector<Prompt> parsed;
  for (size_t i = 0; i < lines.size(); ++i) {
    const Prompt p = parser.parse(lines[i]);
    ASSERT_EQ(prompt_text(p, paper()), lines[i]) << "line " << i + 1;
    if (i < 1528) {
      ASSERT_EQ(p, generated[i]) << "line " << i + 1;
    }
    ++per_category[p.category];
    parsed.push_back(p);
    if (p.is_pair()) {
      EXPECT_NE(p.first.column, p.second.column) << "line " << i + 1;
      auto& pairs = p.category == PromptCategory::sequence ? sequence_pairs : simultaneous_pairs;
      pairs.insert({std::min(p.first.column, p.second.column), std::max(p.first.column, p.second.column)});
    }
  }
  EXPECT_EQ(per_category[PromptCategory::single], 252);
  EXPECT_EQ(per_category[PromptCategory::repeat], 492);
  EXPECT_EQ(per_category[PromptCategory::flip], 784);
  EXPECT_EQ(per_category[PromptCategory::sequence], 3128);
  EXPECT_EQ(per_category[PromptCategory::simultaneous], 3120);
  // The release's pairs have the layout generation follows: 8 prompts per
  // pair (A then B with the four sign combinations, then B then A). It drew
  // one sequence pair twice; generation draws distinct pairs.
  for (size_t g = 1528; g < parsed.size(); g += 8) {
    const Clause a{parsed[g].first.column, 1}, b{parsed[g].second.column, 1};
    int k = 0;
    for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}})
      for (int sx : {1, -1})
        for (int sy : {1, -1}) {
          const Prompt expected{parsed[g].category, {x.column, sx}, {y.column, sy}, 1};
          EXPECT_EQ(parsed[g + k++], expected) << "line " << g + k;
        }
  }
  EXPECT_EQ(sequence_pairs.size(), 390u);
  EXPECT_EQ(simultaneous_pairs.size(), 390u);
}

TEST(KpgPrompts, GenerationRoundTripsAndIsReproducible) {
  const PromptParser parser(paper());
  for (FlipWording w : {FlipWording::release, FlipWording::fixed}) {
    const std::vector<Prompt> all = generate_prompts({.seed = 7});
    std::set<std::string> texts;
    for (const Prompt& p : all) {
      const std::string text = prompt_text(p, paper(), w);
      EXPECT_EQ(parser.parse(text), p) << text;
      texts.insert(text);
    }
    EXPECT_EQ(texts.size(), all.size());  // no prompt twice
  }
  EXPECT_EQ(generate_prompts({.seed = 7}), generate_prompts({.seed = 7}));
  EXPECT_NE(generate_prompts({.seed = 7}), generate_prompts({.seed = 8}));
  EXPECT_EQ(generate_prompts({.seed = 1, .sequence_pairs = 2, .simultaneous_pairs = 0}).size(), 1528u + 16u);
  EXPECT_THROW(generate_prompts({.sequence_pairs = 392 * 391 / 2 + 1}), Error);
}

TEST(KpgPrompts, ParserMapsOntoTheOfficialColumnOrder) {
  // The official catalog holds gvp ud in column 389.
  const PromptParser parser(Catalog::get(Profile::official));
  EXPECT_EQ(parser.parse("the person moves upwards").first, (Clause{389, 1}));
  EXPECT_EQ(parser.parse("the person moves rightwards").first, (Clause{390, 1}));
}

TEST(KpgPrompts, RefusesFreeText) {
  const PromptParser parser(paper());
  for (const char* bad : {"", "a person walks forward", "left wrist moves upwards four times",
                          "left wrist moves upwards then", "left wrist moves upwards. Simultaneously, jumps",
                          "left wrist moves upwards then downwards then upwards", "Left wrist moves upwards"}) {
    try {
      parser.parse(bad);
      ADD_FAILURE() << "parsed: " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("not a KPG prompt: '") + bad + "'");
    }
  }
}

TEST(KpgPrompts, FileErrorsNameTheLine) {
  const auto path = std::filesystem::temp_directory_path() / "kpe_test_prompts.txt";
  {
    std::ofstream out(path);
    out << "left wrist moves upwards\nright elbow moves away from head twice\nhello there\n";
  }
  const PromptParser parser(paper());
  try {
    read_prompt_file(path.string(), parser);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + " line 3: not a KPG prompt: 'hello there'");
  }
  std::filesystem::remove(path);
  EXPECT_THROW(read_prompt_file(path.string(), parser), InputError);
}

}  // namespace
}  // namespace kpe
