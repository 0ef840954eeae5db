#include "host/kpg/kpg_report.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/base/error.h"
#include "host/hdf5/atomic_output.h"

namespace kpe {
namespace {

using nlohmann::ordered_json;

// Each key's accuracy and count, with the amplitude criterion's accuracy
// of the same prompts.
ordered_json accuracy_map(const std::map<std::string, AccuracyCount>& m,
                          const std::map<std::string, AccuracyCount>& amplitude) {
  ordered_json out = ordered_json::object();
  for (const auto& [key, a] : m) {
    const auto found = amplitude.find(key);
    out[key] = {{"accuracy", a.accuracy},
                {"accuracy_amplitude", found == amplitude.end() ? 0.0 : found->second.accuracy},
                {"count", a.count}};
  }
  return out;
}

ordered_json optional_json(const std::optional<bool>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string format(const char* fmt, double a, double b = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

std::string kpg_report_json(const KpgEvalResult& r) {
  const KpgScore& s = r.score;
  ordered_json j;
  const KpgScore& a = r.amplitude_score;
  // accuracy is always the paper's sign rule, accuracy_amplitude always the
  // amplitude criterion; the rest follows the chosen criterion.
  j["accuracy"] = r.sign_score.accuracy;
  j["accuracy_amplitude"] = a.accuracy;
  j["criterion"] = criterion_id(r.criterion);
  j["evaluated"] = s.evaluated;
  j["not_evaluated"] = s.not_evaluated;
  j["per_type"] = accuracy_map(s.per_type, a.per_type);
  j["per_category"] = accuracy_map(s.per_category, a.per_category);
  if (s.replications)
    j["replications"] = {{"mean", s.replications->mean}, {"conf_interval", s.replications->conf_interval},
                         {"count", s.replications->count}};
  j["activity"] = s.activity;
  j["min_run"] = r.min_run;
  j["device"] = r.device;
  ordered_json samples = ordered_json::array();
  for (const KpgSample& x : r.samples) {
    ordered_json e;
    e["name"] = x.name;
    e["prompt"] = x.prompt;
    e["category"] = category_id(x.target.category);
    e["hit"] = optional_json(x.hit);
    e["hit_amplitude"] = optional_json(x.hit_amplitude);
    if (r.criterion != Criterion::sign) e["hit_sign"] = optional_json(x.hit_sign);
    e["frames"] = x.frames ? ordered_json::array({x.frames->first, x.frames->last}) : ordered_json(nullptr);
    e["amplitude"] = x.amplitude ? ordered_json(*x.amplitude) : ordered_json(nullptr);
    samples.push_back(std::move(e));
  }
  j["samples"] = std::move(samples);
  // Names and prompts are file content: bytes that are not UTF-8 become
  // U+FFFD rather than failing the report.
  return j.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

std::string kpg_samples_csv(const KpgEvalResult& r) {
  std::string out = "name,prompt,category,hit,first_frame,last_frame,hit_amplitude,amplitude\n";
  for (const KpgSample& x : r.samples) {
    out += csv_field(x.name) + "," + csv_field(x.prompt) + "," + std::string(category_id(x.target.category)) + ",";
    out += x.hit ? (*x.hit ? "1" : "0") : "";
    // Eight fields on every row: a miss or a prompt not evaluated has no
    // frames, two empty fields (",," after hit), not one.
    out += x.frames ? "," + std::to_string(x.frames->first) + "," + std::to_string(x.frames->last) : std::string(",,");
    out += ",";
    out += x.hit_amplitude ? (*x.hit_amplitude ? "1" : "0") : "";
    out += "," + (x.amplitude ? format("%.9g", *x.amplitude) : std::string());
    out += "\n";
  }
  return out;
}

std::string kpg_markdown_row(const KpgEvalResult& r) {
  const KpgScore& s = r.score;
  const std::string interval =
      s.replications ? format("%.2f +- %.2f", 100 * s.replications->mean, 100 * s.replications->conf_interval) : "-";
  return "| KPG accuracy (%) | amplitude accuracy (%) | 95% interval | activity (%) | evaluated | not evaluated |\n"
         "|---|---|---|---|---|---|\n| " + format("%.2f", 100 * r.sign_score.accuracy) + " | " +
         format("%.2f", 100 * r.amplitude_score.accuracy) + " | " + interval + " | " +
         format("%.2f", 100 * s.activity) + " | " + std::to_string(s.evaluated) + " | " +
         std::to_string(s.not_evaluated) + " |\n";
}

std::string kpg_table(const KpgEvalResult& r) {
  const KpgScore& s = r.score;
  std::string out;
  auto row = [&out](const std::string& name, const AccuracyCount& a) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "  %-14s %7.2f%%  %8lld\n", name.c_str(), 100 * a.accuracy,
                  static_cast<long long>(a.count));
    out += buf;
  };
  out += "KPG accuracy " + format("%.2f%%", 100 * r.sign_score.accuracy) + " over " + std::to_string(s.evaluated) +
         " prompts (" + std::to_string(s.not_evaluated) + " not evaluated: phrase unavailable for the skeleton)\n";
  out += "amplitude accuracy " + format("%.2f%%", 100 * r.amplitude_score.accuracy) + " (" +
         std::string(r.criterion == Criterion::adaptive ? "adaptive" : "amplitude") +
         " criterion: runs with a size)\n";
  if (r.criterion != Criterion::sign)
    out += "criterion " + std::string(criterion_id(r.criterion)) + ": the replications, categories and types below\n";
  if (s.replications)
    out += "replications: " + std::to_string(s.replications->count) + ", mean " +
           format("%.2f%% +- %.2f%% (95%%)", 100 * s.replications->mean, 100 * s.replications->conf_interval) + "\n";
  out += "activity " + format("%.2f%%", 100 * s.activity) +
         " (mean fraction of available dynamic phrases with a run)\n";
  out += "  category       accuracy     count\n";
  for (const auto& [k, a] : s.per_category) row(k, a);
  out += "  type           accuracy     count\n";
  for (const auto& [k, a] : s.per_type) row(k, a);
  out += "min run " + std::to_string(r.min_run) + " frames, KP on " + r.device + ", " + std::to_string(r.frames) +
         " frames in " + format("%.2f s", r.seconds) + "\n";
  return out;
}

}  // namespace kpe
