#include "engine/joint/kp_edit.h"

#include <charconv>
#include <sstream>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe::joint {
namespace {

int64_t frame_of(const std::string& word, const std::string& context, const char* what) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size() || v < 0)
    throw InputError(context + ": " + what + " " + shown_text(word) + " is not a frame number (0, 1, 2, ...)");
  return v;
}

// The column and the sign of its wording (+1 for an identifier).
std::pair<int, int> phrase_of(const std::string& phrase, const Catalog& catalog, const std::string& context) {
  for (int c = 0; c < catalog.size(); ++c) {
    if (catalog[c].id() == phrase) return {c, 1};
    if (catalog[c].text(1) == phrase) return {c, 1};
    if (catalog[c].text(-1) == phrase) return {c, -1};
  }
  throw InputError(context + ": unknown phrase " + shown_text(phrase) +
                   " (a catalog identifier such as pp:left_wrist:ud, or a phrase text such as "
                   "'left wrist moves upwards'; docs/phrases.md lists them)");
}

}  // namespace

KpEdit parse_kp_edit(std::string_view text, const Catalog& catalog) {
  const std::string context = "--edit " + shown_text(std::string(text));
  std::istringstream in{std::string(text)};
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  if (words.size() < 5)
    throw InputError(context + ": expected \"SEQUENCE PHRASE SIGN FIRST LAST\" (" + std::to_string(words.size()) +
                     " words)");
  const size_t n = words.size();
  std::string phrase = words[1];
  for (size_t i = 2; i + 3 < n; ++i) phrase += " " + words[i];
  KpEdit edit;
  edit.sequence = words[0];
  const auto [column, wording] = phrase_of(phrase, catalog, context);
  edit.column = column;
  const std::string& sign = words[n - 3];
  int value = 0;
  if (sign == "+1" || sign == "1") value = 1;
  else if (sign == "-1") value = -1;
  else if (sign != "0" && sign != "+0" && sign != "-0")
    throw InputError(context + ": sign " + shown_text(sign) + " is not +1, -1 or 0");
  edit.value = value * wording;
  edit.first = frame_of(words[n - 2], context, "FIRST");
  edit.last = frame_of(words[n - 1], context, "LAST");
  if (edit.first > edit.last)
    throw InputError(context + ": FIRST " + std::to_string(edit.first) + " is after LAST " + std::to_string(edit.last));
  return edit;
}

}  // namespace kpe::joint
