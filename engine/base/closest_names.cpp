#include "engine/base/closest_names.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "engine/base/shown_text.h"

namespace kpe {
namespace {

// Levenshtein distance of a and b, both short (see the length filter).
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string no_such_sequence(const std::string& file, const std::vector<std::string>& names,
                             const std::string& name) {
  return file + ": no sequence " + shown_text(name) + did_you_mean(closest_names(names, name)) + " (`kpe info --names " +
         file + "` lists its " + std::to_string(names.size()) + " names)";
}

std::vector<std::string> closest_names(const std::vector<std::string>& names, std::string_view wanted,
                                       size_t at_most) {
  std::vector<std::string> out;
  if (wanted.empty() || at_most == 0) return out;
  // Ending in it first (a dataset prefix left out), then holding it.
  for (const bool suffix : {true, false})
    for (const std::string& name : names) {
      if (out.size() == at_most) return out;
      const bool ends = name.size() > wanted.size() && name.ends_with(wanted);
      if (suffix ? ends : !ends && name.find(wanted) != std::string::npos && name != wanted) out.push_back(name);
    }
  if (!out.empty()) return out;
  const size_t limit = std::max<size_t>(2, wanted.size() / 4);
  std::vector<std::pair<size_t, size_t>> near;  // (distance, index)
  for (size_t n = 0; n < names.size(); ++n) {
    const std::string& name = names[n];
    const size_t gap = name.size() > wanted.size() ? name.size() - wanted.size() : wanted.size() - name.size();
    if (gap > limit) continue;  // at least that far: no table needed
    const size_t distance = edit_distance(name, wanted);
    if (distance <= limit) near.emplace_back(distance, n);
  }
  // The nearest only: a name two edits away hides those four away.
  std::stable_sort(near.begin(), near.end());
  for (size_t k = 0; k < near.size() && k < at_most && near[k].first == near[0].first; ++k)
    out.push_back(names[near[k].second]);
  return out;
}

std::string did_you_mean(const std::vector<std::string>& near) {
  std::string out;
  for (size_t k = 0; k < near.size(); ++k)
    out += (k == 0 ? "; did you mean " : k + 1 == near.size() ? " or " : ", ") + shown_text(near[k]);
  if (!near.empty()) out += "?";
  return out;
}

}  // namespace kpe
