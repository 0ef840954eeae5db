#include "host/kpg/kpg_report.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/base/error.h"
#include "host/hdf5/atomic_output.h"

namespace kpe {
namespace {

using nlohmann::ordered_json;

ordered_json accuracy_map(const std::map<std::string, AccuracyCount>& m) {
  ordered_json out = ordered_json::object();
  for (const auto& [key, a] : m) out[key] = {{"accuracy", a.accuracy}, {"count", a.count}};
  return out;
}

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
  j["accuracy"] = s.accuracy;
  j["evaluated"] = s.evaluated;
  j["not_evaluated"] = s.not_evaluated;
  j["per_type"] = accuracy_map(s.per_type);
  j["per_category"] = accuracy_map(s.per_category);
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
    e["hit"] = x.hit ? ordered_json(*x.hit) : ordered_json(nullptr);
    e["frames"] = x.frames ? ordered_json::array({x.frames->first, x.frames->last}) : ordered_json(nullptr);
    samples.push_back(std::move(e));
  }
  j["samples"] = std::move(samples);
  // Names and prompts are file content: bytes that are not UTF-8 become
  // U+FFFD rather than failing the report.
  return j.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

std::string kpg_samples_csv(const KpgEvalResult& r) {
  std::string out = "name,prompt,category,hit,first_frame,last_frame\n";
  for (const KpgSample& x : r.samples) {
    out += csv_field(x.name) + "," + csv_field(x.prompt) + "," + std::string(category_id(x.target.category)) + ",";
    out += x.hit ? (*x.hit ? "1" : "0") : "";
    // Six fields on every row: a miss or a prompt not evaluated has no frames,
    // two empty fields (",," after hit), not one.
    out += x.frames ? "," + std::to_string(x.frames->first) + "," + std::to_string(x.frames->last) : std::string(",,");
    out += "\n";
  }
  return out;
}

std::string kpg_markdown_row(const KpgEvalResult& r) {
  const KpgScore& s = r.score;
  const std::string interval =
      s.replications ? format("%.2f +- %.2f", 100 * s.replications->mean, 100 * s.replications->conf_interval) : "-";
  return "| KPG accuracy (%) | 95% interval | activity (%) | evaluated | not evaluated |\n"
         "|---|---|---|---|---|\n| " + format("%.2f", 100 * s.accuracy) + " | " + interval + " | " +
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
  out += "KPG accuracy " + format("%.2f%%", 100 * s.accuracy) + " over " + std::to_string(s.evaluated) +
         " prompts (" + std::to_string(s.not_evaluated) + " not evaluated: phrase unavailable for the skeleton)\n";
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
