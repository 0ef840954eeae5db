#include "engine/kpg/prompt_parser.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/base/text_lines.h"
#include "engine/io/whole_file.h"

namespace kpe {
namespace {

constexpr std::string_view kSimultaneously = ". Simultaneously, ";
constexpr std::string_view kThen = " then ";

bool strip_suffix(std::string_view& text, std::string_view suffix) {
  if (!text.ends_with(suffix)) return false;
  text.remove_suffix(suffix.size());
  return true;
}

}  // namespace

PromptParser::PromptParser(const Catalog& catalog) : catalog_(catalog) {
  for (int c = 0; c < catalog.size(); ++c)
    for (int sign : {1, -1}) {
      clauses_.emplace(catalog[c].text(sign), Clause{c, sign});
      const Prompt flip{PromptCategory::flip, {c, sign}, {}, 1};
      for (FlipWording w : {FlipWording::release, FlipWording::fixed})
        flips_.emplace(catalog[c].flip_text(sign, w), flip);
    }
}

const Clause* PromptParser::clause(std::string_view text) const {
  const auto it = clauses_.find(std::string(text));
  return it == clauses_.end() ? nullptr : &it->second;
}

Prompt PromptParser::parse(std::string_view text) const {
  if (const Clause* c = clause(text)) return {PromptCategory::single, *c, {}, 1};
  if (const auto it = flips_.find(std::string(text)); it != flips_.end()) return it->second;
  for (auto [suffix, times] : {std::pair{std::string_view(" twice"), 2}, std::pair{std::string_view(" three times"), 3}}) {
    std::string_view rest = text;
    if (strip_suffix(rest, suffix))
      if (const Clause* c = clause(rest)) return {PromptCategory::repeat, *c, {}, times};
  }
  // Phrase texts contain neither separator, so the first one found splits.
  for (auto [sep, category] : {std::pair{kSimultaneously, PromptCategory::simultaneous},
                               std::pair{kThen, PromptCategory::sequence}}) {
    const size_t at = text.find(sep);
    if (at == std::string_view::npos) continue;
    const Clause* a = clause(text.substr(0, at));
    const Clause* b = clause(text.substr(at + sep.size()));
    if (a && b) return {category, *a, *b, 1};
  }
  throw InputError("not a KPG prompt: " + shown_text(text));
}

std::string read_prompt_text(const std::string& path) {
  return read_whole_file(path, "prompt file", kMaxPromptFileBytes);
}

namespace {

template <class F>
void for_each_prompt_line(std::string_view text, F&& f) {
  for_each_line(text, [&](std::string_view line) {
    if (line.ends_with('\r')) line.remove_suffix(1);
    f(line);
  });
}

}  // namespace

int64_t count_prompt_lines(std::string_view text) {
  int64_t count = 0;
  for_each_prompt_line(text, [&](std::string_view) { ++count; });
  return count;
}

std::vector<std::string> prompt_lines_at(std::string_view text, std::span<const int64_t> wanted) {
  std::vector<std::string> lines;
  lines.reserve(wanted.size());
  int64_t number = 0;
  for_each_prompt_line(text, [&](std::string_view line) {
    if (lines.size() < wanted.size() && wanted[lines.size()] == number) lines.emplace_back(line);
    ++number;
  });
  return lines;
}

std::vector<Prompt> read_prompt_file(const std::string& path, const PromptParser& parser) {
  const std::string text = read_prompt_text(path);
  std::vector<Prompt> prompts;
  for_each_prompt_line(text, [&](std::string_view line) {
    try {
      prompts.push_back(parser.parse(line));
    } catch (const InputError& e) {
      throw InputError(path + " line " + std::to_string(prompts.size() + 1) + ": " + e.what());
    }
  });
  return prompts;
}

}  // namespace kpe
