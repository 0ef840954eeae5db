#include "engine/kpg/phrase_query.h"

#include <algorithm>

#include "engine/base/closest_names.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

std::string_view trimmed(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const size_t last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::string not_a_query(std::string_view text) {
  return "not a query: " + shown_text(text) +
         " (a KPG prompt, or phrase names such as pp:left_wrist:ud+ joined by '&')";
}

// "pp:left_wrist:ud+" for every column and sign of the catalog, in column
// order: what an unknown name is compared with.
std::vector<std::string> signed_ids(const Catalog& catalog) {
  std::vector<std::string> ids;
  ids.reserve(2 * catalog.size());
  for (int c = 0; c < catalog.size(); ++c)
    for (int sign : {1, -1}) ids.push_back(clause_name({c, sign}, catalog));
  return ids;
}

// "unknown phrase 'NAME' in query 'TEXT'; did you mean 'A', 'B' or 'C'?"
[[noreturn]] void unknown_phrase(std::string_view name, std::string_view text, const Catalog& catalog) {
  throw InputError("unknown phrase " + shown_text(name) + " in query " + shown_text(text) +
                   did_you_mean(closest_names(signed_ids(catalog), name)));
}

// One part of a conjunction: a signed phrase name, or a single clause's
// prompt text ("left wrist moves upwards").
Clause clause_of(std::string_view part, std::string_view text, const PromptParser& parser) {
  const Catalog& catalog = parser.catalog();
  if (part.find(':') == std::string_view::npos) {
    try {
      const Prompt p = parser.parse(part);
      if (p.category == PromptCategory::single) return p.first;
    } catch (const InputError&) {
    }
    throw InputError(not_a_query(text));
  }
  const char sign_char = part.empty() ? '\0' : part.back();
  if (sign_char != '+' && sign_char != '-') {
    const std::string name(part);
    for (int c = 0; c < catalog.size(); ++c)
      if (catalog[c].id() == name)
        throw InputError("phrase " + shown_text(part) + " in query " + shown_text(text) + " needs a sign: " +
                         name + "+ or " + name + "-");
    unknown_phrase(part, text, catalog);
  }
  const std::string id(part.substr(0, part.size() - 1));
  for (int c = 0; c < catalog.size(); ++c)
    if (catalog[c].id() == id) return {c, sign_char == '+' ? 1 : -1};
  unknown_phrase(part, text, catalog);
}

}  // namespace

PhraseQuery query_of(const Prompt& prompt) {
  PhraseQuery q;
  q.category = prompt.category;
  q.clauses.push_back(prompt.first);
  if (prompt.is_pair()) q.clauses.push_back(prompt.second);
  q.repetitions = prompt.category == PromptCategory::repeat ? prompt.repetitions : 1;
  return q;
}

PhraseQuery parse_query(std::string_view text, const PromptParser& parser) {
  const std::string_view whole = trimmed(text);
  try {
    return query_of(parser.parse(whole));
  } catch (const InputError&) {
  }
  // Neither a prompt nor anything with a phrase name or a '&' in it.
  if (whole.find_first_of(":&") == std::string_view::npos) throw InputError(not_a_query(text));
  PhraseQuery q;
  q.category = PromptCategory::simultaneous;
  size_t start = 0;
  while (true) {
    const size_t end = whole.find('&', start);
    const std::string_view part = trimmed(whole.substr(start, end == std::string_view::npos ? end : end - start));
    if (part.empty()) throw InputError(not_a_query(text));
    q.clauses.push_back(clause_of(part, text, parser));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (q.clauses.size() == 1) q.category = PromptCategory::single;
  return q;
}

std::string clause_name(const Clause& clause, const Catalog& catalog) {
  return catalog[clause.column].id() + (clause.sign > 0 ? "+" : "-");
}

}  // namespace kpe
