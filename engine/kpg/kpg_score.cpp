#include "engine/kpg/kpg_score.h"

#include <cmath>
#include <set>

namespace kpe {
namespace {

struct Tally {
  int64_t hits = 0, count = 0;
  void add(bool hit) { hits += hit; ++count; }
  AccuracyCount result() const { return {count ? static_cast<double>(hits) / count : 0.0, count}; }
};

std::map<std::string, AccuracyCount> results(const std::map<std::string, Tally>& tallies) {
  std::map<std::string, AccuracyCount> out;
  for (const auto& [key, tally] : tallies) out[key] = tally.result();
  return out;
}

}  // namespace

int replication_of(const std::string& name) {
  if (!name.starts_with("rep")) return -1;
  const size_t slash = name.find('/');
  if (slash == std::string::npos || slash == 3) return -1;
  int r = 0;
  for (size_t i = 3; i < slash; ++i) {
    if (name[i] < '0' || name[i] > '9' || r > 1'000'000) return -1;
    r = r * 10 + (name[i] - '0');
  }
  return r;
}

KpgScore score_samples(const std::vector<KpgSample>& samples, const Catalog& catalog,
                       std::optional<bool> KpgSample::*hit_of) {
  KpgScore score;
  Tally all;
  std::map<std::string, Tally> types, categories;
  std::map<int, Tally> replications;
  double activity = 0.0;
  for (const KpgSample& s : samples) {
    activity += s.activity;
    const std::optional<bool>& hit = s.*hit_of;
    if (!hit) { ++score.not_evaluated; continue; }
    all.add(*hit);
    categories[std::string(category_id(s.target.category))].add(*hit);
    std::set<std::string> clause_types{std::string(type_id(catalog[s.target.first.column].type))};
    if (s.target.is_pair()) clause_types.insert(std::string(type_id(catalog[s.target.second.column].type)));
    for (const std::string& t : clause_types) types[t].add(*hit);
    if (s.replication >= 0) replications[s.replication].add(*hit);
  }
  score.accuracy = all.result().accuracy;
  score.evaluated = all.count;
  score.per_type = results(types);
  score.per_category = results(categories);
  score.activity = samples.empty() ? 0.0 : activity / static_cast<double>(samples.size());
  if (!replications.empty()) {
    ReplicationSummary r;
    r.count = static_cast<int64_t>(replications.size());
    for (const auto& [_, t] : replications) r.mean += t.result().accuracy / r.count;
    double variance = 0.0;
    for (const auto& [_, t] : replications) variance += std::pow(t.result().accuracy - r.mean, 2) / r.count;
    r.conf_interval = 1.96 * std::sqrt(variance) / std::sqrt(static_cast<double>(r.count));
    score.replications = r;
  }
  return score;
}

}  // namespace kpe
