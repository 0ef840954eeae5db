#include "host/view/view_data.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "engine/base/closest_names.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/describe/kp_difference.h"
#include "engine/describe/timeline_rows.h"
#include "host/hdf5/file_info.h"
#include "host/view/viewed_motion.h"

namespace kpe {
namespace {

using nlohmann::json;

// A corpus and the reader of its motions for the viewer.
struct OpenCorpus {
  explicit OpenCorpus(const std::string& path, const ViewRequest& r, ThreadPool& pool)
      : reader(open_corpus(path)), motions(reader, r.profile, r.min_run, pool) {
    for (size_t n = 0; n < reader.names().size(); ++n) index.emplace(reader.names()[n], static_cast<int64_t>(n));
  }
  static CorpusReader open_corpus(const std::string& path) {
    if (describe_h5(path).value("kind", "") == "kp")
      throw InputError(path + ": a KP file holds no joints; view the motion corpus it was extracted from");
    return CorpusReader::open(path);
  }
  int64_t find(const std::string& name) const {
    const auto it = index.find(name);
    if (it == index.end()) throw InputError(no_such_sequence(reader.path(), reader.names(), name));
    return it->second;
  }

  CorpusReader reader;
  ViewedMotionReader motions;
  std::unordered_map<std::string, int64_t> index;
};

// The sequences shown, in order: the names asked for (each once), or the
// first max_sequences.
std::vector<int64_t> shown_sequences(const ViewRequest& r, const OpenCorpus& corpus) {
  std::vector<int64_t> shown;
  if (r.names.empty()) {
    for (int64_t n = 0; n < std::min(r.max_sequences, corpus.reader.sequences()); ++n) shown.push_back(n);
    return shown;
  }
  for (const std::string& name : r.names)
    if (const int64_t n = corpus.find(name); std::find(shown.begin(), shown.end(), n) == shown.end())
      shown.push_back(n);
  return shown;
}

// Runs as flat [first, length, sign, ...] per column, for the columns drawn.
json runs_json(const KpTimeline& timeline, const std::vector<int>& columns) {
  json runs = json::object();
  for (int c : columns) {
    json flat = json::array();
    for (const ValueRun& r : timeline.columns[c]) {
      flat.push_back(r.frames.first);
      flat.push_back(r.frames.length());
      flat.push_back(static_cast<int>(r.value));
    }
    runs[std::to_string(c)] = std::move(flat);
  }
  return runs;
}

// The phrases of a span the page lists, in describe's order; the rest are
// counted (as `describe --max-phrases` does), which keeps a span's text
// the same size however many relations hold in it.
constexpr size_t kSpanPhrases = 12;

json spans_json(const MotionDescription& d) {
  json spans = json::array();
  for (const DescriptionSpan& s : d.spans) {
    json phrases = json::array();
    for (size_t k = 0; k < std::min(s.phrases.size(), kSpanPhrases); ++k) {
      const DescribedPhrase& p = s.phrases[k];
      phrases.push_back({{"text", p.text}, {"first", p.frames.first}, {"last", p.frames.last}});
    }
    spans.push_back({{"first", s.frames.first},
                     {"last", s.frames.last},
                     {"phrases", std::move(phrases)},
                     {"more", s.phrases.size() - std::min(s.phrases.size(), kSpanPhrases)}});
  }
  return spans;
}

// One motion's own part: what the page shows of it. Coordinates in
// millimetres, as integers: a third of the text of floats, and finer than
// any pixel.
json motion_json(const ViewedMotion& m, const std::vector<int>& columns) {
  json joints = json::array();
  for (float v : m.joints) joints.push_back(std::lround(static_cast<double>(v) * 1000.0));
  return {{"name", one_line(m.name)},
          {"text", one_line(m.text)},
          {"fps", m.fps},
          {"sourceFrames", m.source_frames},
          {"frames", m.frames},
          {"shownFrames", m.shown_frames},
          {"present", m.present},
          {"joints", std::move(joints)},
          {"runs", runs_json(m.timeline, columns)},
          {"drawnFrames", m.timeline.drawn_frames},
          {"describedFrames", m.description.described_frames},
          {"spans", spans_json(m.description)}};
}

json rows_json(const std::vector<TimelineRowGroup>& groups) {
  json rows = json::array();
  for (const TimelineRowGroup& g : groups) rows.push_back({{"type", type_id(g.type)}, {"columns", g.columns}});
  return rows;
}

std::vector<int> all_columns(const std::vector<TimelineRowGroup>& groups) {
  std::vector<int> columns;
  for (const TimelineRowGroup& g : groups) columns.insert(columns.end(), g.columns.begin(), g.columns.end());
  return columns;
}

int64_t timeline_cells(const KpTimeline& timeline) {
  int64_t cells = 0;
  for (const std::vector<ValueRun>& column : timeline.columns) cells += static_cast<int64_t>(column.size());
  return cells;
}

void check_limits(const ViewRequest& r) {
  if (r.max_sequences < 1) throw Error("--max-sequences " + std::to_string(r.max_sequences) + ": must be at least 1");
  if (r.max_frames < 2) throw Error("--max-frames " + std::to_string(r.max_frames) + ": must be at least 2");
  if (r.min_run < 1) throw Error("--min-run " + std::to_string(r.min_run) + ": must be at least 1");
}

}  // namespace

ViewData view_data(const ViewRequest& r) {
  check_limits(r);
  ThreadPool pool(r.threads);
  const OpenCorpus input(r.input, r, pool);
  std::optional<OpenCorpus> other;
  if (!r.compare.empty()) other.emplace(r.compare, r, pool);
  const std::vector<int64_t> shown = shown_sequences(r, input);
  // Every name is found in the compared corpus before any motion is read.
  std::vector<int64_t> other_index;
  if (other)
    for (int64_t n : shown) other_index.push_back(other->find(input.reader.names()[n]));

  const Catalog& catalog = Catalog::get(r.profile);
  int64_t frames_left = r.max_frames, cells_left = r.max_cells;
  json motions = json::array();
  std::vector<uint8_t> drawn_columns(kNumPhrases, 0);
  size_t k = 0;
  // Compared, both motions share the budget left: each gets half of it.
  const int64_t share = other ? 2 : 1;
  for (; k < shown.size() && frames_left / share >= 2 && cells_left / share > 0; ++k) {
    const ViewedMotion m = input.motions.read(shown[k], frames_left / share, cells_left / share);
    std::optional<ViewedMotion> o;
    if (other) o = other->motions.read(other_index[k], frames_left / share, cells_left / share);
    for (const ViewedMotion* v : std::array<const ViewedMotion*, 2>{&m, o ? &*o : nullptr})
      if (v) {
        frames_left -= v->shown_frames;
        cells_left -= std::max(timeline_cells(v->timeline), static_cast<int64_t>(v->description.runs.size()));
      }
    std::vector<const KpTimeline*> timelines{&m.timeline};
    if (o) timelines.push_back(&o->timeline);
    // A phrase is a row when either file's skeleton has it.
    std::vector<uint8_t> available = input.motions.available();
    if (other)
      for (int c = 0; c < kNumPhrases; ++c) available[c] |= other->motions.available()[c];
    std::vector<TimelineRowGroup> rows = timeline_rows(timelines, catalog, available, r.min_run);
    order_rows(rows, m.largest_amplitude);  // the largest run amplitude first
    const std::vector<int> columns = all_columns(rows);
    for (int c : columns) drawn_columns[c] = 1;
    json entry = motion_json(m, columns);
    entry["rows"] = rows_json(rows);
    if (o) {
      entry["other"] = motion_json(*o, columns);
      const KpDifference d =
          kp_difference({m.kp.data(), m.shown_frames}, {o->kp.data(), o->shown_frames}, std::max<int64_t>(cells_left, 1));
      json diff = json::object();
      for (int c : columns) {
        json flat = json::array();
        for (const FrameRange& f : d.columns[c]) {
          flat.push_back(f.first);
          flat.push_back(f.length());
        }
        if (!flat.empty()) diff[std::to_string(c)] = std::move(flat);
      }
      entry["diff"] = std::move(diff);
      entry["comparedFrames"] = d.compared_frames;
    }
    motions.push_back(std::move(entry));
  }

  json phrases = json::object();
  for (int c = 0; c < kNumPhrases; ++c)
    if (drawn_columns[c])
      phrases[std::to_string(c)] = {{"id", catalog[c].id()}, {"pos", catalog[c].text(1)}, {"neg", catalog[c].text(-1)}};
  const json page = {{"file", one_line(r.input)},
                     {"compareFile", one_line(r.compare)},
                     {"profile", profile_id(r.profile)},
                     {"kpFps", kKpFps},
                     {"minRun", r.min_run},
                     {"sequences", input.reader.sequences()},
                     {"asked", shown.size()},
                     {"limits", {{"maxSequences", r.max_sequences}, {"maxFrames", r.max_frames}, {"maxCells", r.max_cells}}},
                     {"phrases", std::move(phrases)},
                     {"motions", std::move(motions)}};
  return {script_safe_json(page.dump(-1, ' ', false, json::error_handler_t::replace)), input.reader.sequences(),
          static_cast<int64_t>(k), r.max_frames - frames_left};
}

std::string script_safe_json(std::string_view json) {
  std::string out;
  out.reserve(json.size());
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xe2' && i + 2 < json.size() && json[i + 1] == '\x80' && (json[i + 2] == '\xa8' || json[i + 2] == '\xa9')) {
      out += json[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace kpe
