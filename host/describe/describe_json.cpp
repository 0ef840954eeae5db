#include "host/describe/describe_json.h"

#include <nlohmann/json.hpp>

#include "host/describe/describe_run.h"

namespace kpe {
namespace {

using nlohmann::ordered_json;

// Names are file content: bytes that are not UTF-8 become U+FFFD rather
// than failing the output.
std::string dumped(const ordered_json& j) { return j.dump(2, ' ', false, ordered_json::error_handler_t::replace); }

// `text` (a value dumped at depth 0) as it appears `spaces` deeper.
std::string indented(const std::string& text, int spaces) {
  const std::string pad(spaces, ' ');
  std::string out = pad;
  for (char c : text) {
    out += c;
    if (c == '\n') out += pad;
  }
  return out;
}

std::vector<double> seconds_of(const FrameRange& r, double fps) {
  return {static_cast<double>(r.first) / fps, static_cast<double>(r.last + 1) / fps};
}

// "    \"KEY\": [\n      ITEM,\n      ITEM\n    ]" with each item dumped
// as it comes, or "    \"KEY\": []".
template <class Items, class ToJson>
void write_array(const std::function<void(std::string_view)>& write, const char* key, const Items& items,
                 ToJson&& to_json) {
  write(std::string("    \"") + key + "\": [");
  if (items.empty()) {
    write("]");
    return;
  }
  bool first = true;
  for (const auto& item : items) {
    write((first ? "\n" : ",\n") + indented(dumped(to_json(item)), 6));
    first = false;
  }
  write("\n    ]");
}

}  // namespace

DescribeJsonWriter::DescribeJsonWriter(std::function<void(std::string_view)> write) : write_(std::move(write)) {}

void DescribeJsonWriter::add(const Catalog& catalog, const DescribedMotion& m) {
  const MotionDescription& d = m.description;
  write_(first_ ? "[\n  {\n" : ",\n  {\n");
  first_ = false;
  ordered_json head;
  head["name"] = m.name;
  head["frames"] = d.frames;
  head["fps"] = d.fps;
  head["criterion"] = criterion_id(d.criterion);
  if (d.criterion != Criterion::sign) {
    head["height"] = d.height;
    ordered_json minimum;
    for (int t = 0; t < kNumPhraseTypes; ++t) minimum[std::string(type_id(static_cast<PhraseType>(t)))] = d.min_amplitude[t];
    head["min_amplitude"] = minimum;
  }
  if (d.cut()) {
    head["described_frames"] = d.described_frames;
    head["max_runs"] = d.max_runs;
  }
  // A value of several lines (min_amplitude) goes on at the key's depth.
  for (const auto& [key, value] : head.items())
    write_("    " + dumped(ordered_json(key)) + ": " + indented(dumped(value), 4).substr(4) + ",\n");
  write_array(write_, "runs", d.runs, [&](const PhraseRun& r) {
    return ordered_json{{"phrase", catalog[r.column].id()}, {"column", r.column}, {"sign", r.sign},
                        {"text", catalog[r.column].text(r.sign)}, {"frames", {r.frames.first, r.frames.last}},
                        {"seconds", seconds_of(r.frames, d.fps)}, {"magnitude", r.magnitude},
                        {"amplitude", d.with_amplitudes ? ordered_json(r.amplitude) : ordered_json(nullptr)}};
  });
  write_(",\n");
  write_array(write_, "sentences", d.spans, [&](const DescriptionSpan& s) {
    std::vector<std::string> phrases;
    for (const DescribedPhrase& p : s.phrases) phrases.push_back(p.text);
    return ordered_json{{"frames", {s.frames.first, s.frames.last}}, {"seconds", seconds_of(s.frames, d.fps)},
                        {"phrases", phrases}};
  });
  write_("\n  }");
}

void DescribeJsonWriter::finish() { write_(first_ ? "[]\n" : "\n]\n"); }

}  // namespace kpe
