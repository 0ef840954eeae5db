#include "engine/base/shown_text.h"

#include <gtest/gtest.h>

#include <string>

namespace kpe {
namespace {

using namespace std::string_literals;

TEST(ShownText, PrintableTextIsQuotedAsItIs) {
  EXPECT_EQ(shown_text(""), "''");
  EXPECT_EQ(shown_text("Hips"), "'Hips'");
  EXPECT_EQ(shown_text("séquence 歩く \xf0\x9f\x8f\x83"), "'séquence 歩く \xf0\x9f\x8f\x83'");
  EXPECT_EQ(shown_text("\xc2\xa0"), "'\xc2\xa0'");  // U+00A0, the first code point after C1
}

TEST(ShownText, ControlBytesAreEscaped) {
  EXPECT_EQ(shown_text("a\nb\rc\td"), R"('a\nb\rc\td')");
  EXPECT_EQ(shown_text("\x1b[2J"), R"('\x1b[2J')");
  EXPECT_EQ(shown_text("a\0b"s), R"('a\x00b')");
  EXPECT_EQ(shown_text("\x01\x1f\x7f"), R"('\x01\x1f\x7f')");
}

TEST(ShownText, CodePointsThatBreakALineAreEscaped) {
  EXPECT_EQ(shown_text("\xc2\x85"), R"('\u0085')");        // NEL, C1
  EXPECT_EQ(shown_text("\xc2\x9b" "2J"), R"('\u009b2J')");  // CSI, C1
  EXPECT_EQ(shown_text("a\xe2\x80\xa8" "b"), R"('a\u2028b')");  // line separator
  EXPECT_EQ(shown_text("\xe2\x80\xae" "cba"), R"('\u202ecba')");  // right-to-left override
  EXPECT_EQ(shown_text("\xe2\x81\xa6"), R"('\u2066')");    // left-to-right isolate
}

// A byte order mark or a zero-width space would make two tokens look alike.
TEST(ShownText, CodePointsThatPrintAsNothingAreEscaped) {
  EXPECT_EQ(shown_text("\xef\xbb\xbfHIERARCHY"), R"('\ufeffHIERARCHY')");
  EXPECT_EQ(shown_text("Hi\xe2\x80\x8bps"), R"('Hi\u200bps')");
  EXPECT_EQ(shown_text("caf\xc3\xa9"), "'caf\xc3\xa9'");  // printable stays as it is
}

TEST(ShownText, BytesThatAreNotUtf8AreEscaped) {
  EXPECT_EQ(shown_text("caf\xe9"), R"('caf\xe9')");                 // Latin-1
  EXPECT_EQ(shown_text("\x9b" "2J"), R"('\x9b2J')");                // a lone C1 byte
  EXPECT_EQ(shown_text("\xe2\x82z"), R"('\xe2\x82z')");             // truncated sequence
  EXPECT_EQ(shown_text("\xc0\xaf"), R"('\xc0\xaf')");               // overlong '/'
  EXPECT_EQ(shown_text("\xed\xa0\x80"), R"('\xed\xa0\x80')");       // surrogate
  EXPECT_EQ(shown_text("\xff\xc3"), R"('\xff\xc3')");               // ends mid-sequence
}

TEST(ShownText, TheQuoteAndTheEscapeCharacterAreEscaped) {
  EXPECT_EQ(shown_text("it's"), R"('it\'s')");
  EXPECT_EQ(shown_text(R"(\x1b)"), R"('\\x1b')");  // the text, not the byte
}

TEST(ShownText, LongContentIsCutWithItsSize) {
  const std::string exact(kShownTextBytes, 'A');
  EXPECT_EQ(shown_text(exact), "'" + exact + "'");
  EXPECT_EQ(shown_text(std::string(1 << 20, 'A')), "'" + exact + "'... (1048576 bytes)");
  // The cut counts bytes of content, not of their escapes.
  std::string escaped_newlines;
  for (size_t i = 0; i < kShownTextBytes; ++i) escaped_newlines += "\\n";
  EXPECT_EQ(shown_text(std::string(kShownTextBytes + 1, '\n')),
            "'" + escaped_newlines + "'... (" + std::to_string(kShownTextBytes + 1) + " bytes)");
  // A character is never split: 'é' (2 bytes) straddling the cut is kept whole.
  const std::string straddling = std::string(kShownTextBytes - 1, 'A') + "\xc3\xa9" + "BB";
  EXPECT_EQ(shown_text(straddling),
            "'" + std::string(kShownTextBytes - 1, 'A') + "\xc3\xa9'... (" +
                std::to_string(kShownTextBytes + 3) + " bytes)");
}

TEST(OneLine, PrintableMessagesAreUnchanged) {
  const std::string message = R"(walk.bvh:3: joint 'a\nb': expected '{', found 'it\'s')";
  EXPECT_EQ(one_line(message), message);
  EXPECT_EQ(one_line(shown_text("\x1b[2J\n\xff")), shown_text("\x1b[2J\n\xff"));
}

TEST(OneLine, ControlsAndBytesThatAreNotUtf8AreEscaped) {
  EXPECT_EQ(one_line("folder/a\nb.bvh: cannot open"), R"(folder/a\nb.bvh: cannot open)");
  EXPECT_EQ(one_line("x\x1b[2J\xe9\xc2\x85"), R"(x\x1b[2J\xe9\u0085)");
  EXPECT_EQ(one_line(R"(C:\motion\it's)"), R"(C:\motion\it's)");  // not quoted: kept as it is
}

TEST(OneLine, LongMessagesAreCutWithTheirSize) {
  const std::string head(kOneLineBytes, 'm');
  EXPECT_EQ(one_line(head), head);
  EXPECT_EQ(one_line(head + "tail"), head + "... (" + std::to_string(kOneLineBytes + 4) + " bytes)");
}

}  // namespace
}  // namespace kpe
