// Query text -> PhraseQuery: every KPG prompt form, signed phrase names and
// their conjunctions, and the refusals (unknown names with the closest ids).
#include <gtest/gtest.h>

#include "engine/base/error.h"
#include "engine/kpg/phrase_query.h"

namespace kpe {
namespace {

const Catalog& paper() { return Catalog::get(Profile::paper); }

int column_of(const std::string& id) {
  for (int c = 0; c < paper().size(); ++c)
    if (paper()[c].id() == id) return c;
  return -1;
}

std::string refusal(const std::string& text) {
  try {
    parse_query(text, PromptParser(paper()));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PhraseQuery, PromptForms) {
  const PromptParser parser(paper());
  const Clause up{column_of("pp:left_wrist:ud"), 1};
  const Clause bend{column_of("lap:left_arm"), -1};
  ASSERT_GE(up.column, 0);
  ASSERT_GE(bend.column, 0);
  using Q = PhraseQuery;
  EXPECT_EQ(parse_query("left wrist moves upwards", parser), (Q{PromptCategory::single, {up}, 1}));
  EXPECT_EQ(parse_query("left wrist moves upwards three times", parser), (Q{PromptCategory::repeat, {up}, 3}));
  EXPECT_EQ(parse_query("left wrist moves upwards then downwards", parser), (Q{PromptCategory::flip, {up}, 1}));
  EXPECT_EQ(parse_query("left wrist moves upwards then left arm bends", parser),
            (Q{PromptCategory::sequence, {up, bend}, 1}));
  EXPECT_EQ(parse_query("left wrist moves upwards. Simultaneously, left arm bends", parser),
            (Q{PromptCategory::simultaneous, {up, bend}, 1}));
  // Each form is what query_of makes of the parsed prompt.
  for (const char* text : {"left arm bends twice", "left arm bends then unbends"})
    EXPECT_EQ(parse_query(text, parser), query_of(parser.parse(text)));
}

TEST(PhraseQuery, PhraseNames) {
  const PromptParser parser(paper());
  const Clause up{column_of("pp:left_wrist:ud"), 1};
  const Clause bend{column_of("lap:left_arm"), -1};
  const Clause fb{column_of("gvp:fb"), 1};
  EXPECT_EQ(parse_query("pp:left_wrist:ud+", parser), (PhraseQuery{PromptCategory::single, {up}, 1}));
  EXPECT_EQ(parse_query("  pp:left_wrist:ud+ &lap:left_arm- & gvp:fb+ ", parser),
            (PhraseQuery{PromptCategory::simultaneous, {up, bend, fb}, 1}));
  // A part may be a single clause's text.
  EXPECT_EQ(parse_query("pp:left_wrist:ud+ & left arm bends", parser),
            (PhraseQuery{PromptCategory::simultaneous, {up, bend}, 1}));
  EXPECT_EQ(clause_name(up, paper()), "pp:left_wrist:ud+");
  EXPECT_EQ(clause_name(bend, paper()), "lap:left_arm-");
}

TEST(PhraseQuery, Refusals) {
  EXPECT_EQ(refusal("left wrist flies"),
            "not a query: 'left wrist flies' (a KPG prompt, or phrase names such as pp:left_wrist:ud+ joined by '&')");
  EXPECT_EQ(refusal("pp:left_wrist:ux+"),
            "unknown phrase 'pp:left_wrist:ux+' in query 'pp:left_wrist:ux+'; did you mean 'pp:left_wrist:ud+'?");
  EXPECT_EQ(refusal("pp:left_wrist:ud"),
            "phrase 'pp:left_wrist:ud' in query 'pp:left_wrist:ud' needs a sign: pp:left_wrist:ud+ or pp:left_wrist:ud-");
  EXPECT_EQ(refusal("pp:left_wrist:ud+ &"),
            "not a query: 'pp:left_wrist:ud+ &' (a KPG prompt, or phrase names such as pp:left_wrist:ud+ joined by '&')");
  EXPECT_EQ(refusal("pp:left_wrist:ud+ & left wrist moves upwards twice").substr(0, 12), "not a query:");
}

}  // namespace
}  // namespace kpe
