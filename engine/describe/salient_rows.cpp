#include "engine/describe/salient_rows.h"

#include <algorithm>
#include <map>

namespace kpe {

std::vector<int> salient_rows(const MotionDescription& d, std::span<const PhraseType> types, int top,
                               bool by_salience, const Catalog& catalog) {
  std::map<int, double> salience;  // column -> its largest run's
  for (const PhraseRun& r : d.runs) {
    const PhraseType type = catalog[r.column].type;
    if (!types.empty() && std::find(types.begin(), types.end(), type) == types.end()) continue;
    double& s = salience.try_emplace(r.column, r.salience).first->second;
    s = std::max(s, r.salience);
  }
  std::vector<int> rows;
  for (const auto& [column, s] : salience) rows.push_back(column);
  std::stable_sort(rows.begin(), rows.end(), [&](int a, int b) { return salience[a] > salience[b]; });
  if (top > 0 && rows.size() > static_cast<size_t>(top)) rows.resize(static_cast<size_t>(top));
  if (!by_salience) std::sort(rows.begin(), rows.end());
  return rows;
}

}  // namespace kpe
