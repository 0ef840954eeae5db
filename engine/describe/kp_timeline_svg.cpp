#include "engine/describe/kp_timeline_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "engine/base/utf8.h"
#include "engine/describe/timeline_rows.h"

namespace kpe {
namespace {

// kTop: where the top axis's labels stand; the rows start kAxisGap below.
constexpr double kLabelWidth = 330, kRowHeight = 11, kGroupGap = 16, kTop = 52, kAxisGap = 22, kMargin = 12;
constexpr double kMaxTicks = 500;
constexpr const char* kPositive = "#1f6fb4";  // +1
constexpr const char* kNegative = "#e8762b";  // -1

// Text as XML 1.0 character data. Besides the markup characters, what XML
// forbids outright becomes U+FFFD: C0 controls other than tab, newline and
// carriage return (a \x01 in a name made the document ill-formed), U+FFFE
// and U+FFFF, and bytes that are not UTF-8 (the document says it is).
std::string xml_escape(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    uint32_t code;
    const int length = utf8_sequence_at(s, i, code);
    const bool allowed = length > 0 && (code >= 0x20 || code == '\t' || code == '\n' || code == '\r') &&
                         code != 0xfffe && code != 0xffff;
    if (!allowed) {
      out += "\xef\xbf\xbd";  // U+FFFD
      i += length > 0 ? length : 1;
      continue;
    }
    switch (code) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out.append(s.substr(i, length));
    }
    i += length;
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void KpTimelineBuilder::end_open_runs(int64_t frames) {
  for (int c = 0; c < kNumPhrases; ++c)
    if (const auto run = runs_[c].finish(frames); run && run->value != 0) timeline_.columns[c].push_back(*run);
}

void KpTimelineBuilder::add(const KpSequence& piece, int64_t first_frame) {
  if (stopped_at_) return;
  for (int64_t i = 0; i < piece.frames; ++i) {
    for (int c = 0; c < kNumPhrases; ++c)
      if (const auto run = runs_[c].feed(first_frame + i, piece.at(i, c)); run && run->value != 0) {
        timeline_.columns[c].push_back(*run);
        ++cells_;
      }
    if (cells_ >= max_cells_) {
      stopped_at_ = first_frame + i + 1;
      end_open_runs(*stopped_at_);
      return;
    }
  }
}

KpTimeline KpTimelineBuilder::finish(int64_t frames) {
  if (!stopped_at_) end_open_runs(frames);
  timeline_.frames = frames;
  timeline_.drawn_frames = stopped_at_.value_or(frames);
  timeline_.max_cells = max_cells_;
  return std::move(timeline_);
}

KpTimeline kp_timeline(const KpSequence& seq) {
  KpTimelineBuilder builder;
  builder.add(seq, 0);
  return builder.finish(seq.frames);
}

std::string kp_timeline_svg(const KpTimeline& timeline, const Catalog& catalog, std::span<const uint8_t> available,
                            const TimelineOptions& options) {
  const int64_t frames = timeline.frames;
  const double cell = std::clamp(1200.0 / std::max<int64_t>(frames, 1), 1.0, 8.0);
  const double plot_width = cell * static_cast<double>(frames);
  const KpTimeline* const drawn[] = {&timeline};
  // The rows asked for (salient_rows.h), grouped by type in their order, or
  // the rows the viewer draws too (timeline_rows.h).
  std::vector<TimelineRowGroup> groups;
  if (options.rows) {
    for (int t = 0; t < kNumPhraseTypes; ++t) {
      TimelineRowGroup g{static_cast<PhraseType>(t), {}};
      for (int c : *options.rows)
        if (catalog[c].type == g.type) g.columns.push_back(c);
      if (!g.columns.empty()) groups.push_back(std::move(g));
    }
  } else {
    groups = timeline_rows(drawn, catalog, available, options.min_run);
  }
  std::string body;
  const double rows_top = kTop + kAxisGap;
  double y = rows_top;
  for (const TimelineRowGroup& group : groups) {
    const std::string type(type_id(group.type));
    body += "<g class=\"type\" data-type=\"" + type + "\">\n";
    body += "<text x=\"" + num(kMargin) + "\" y=\"" + num(y + 11) + "\" font-weight=\"bold\" font-size=\"11\">" +
            type + " (" + std::to_string(group.columns.size()) + ")</text>\n";
    y += kGroupGap;
    for (int c : group.columns) {
      const Phrase& p = catalog[c];
      body += "<g class=\"phrase\" data-phrase=\"" + p.id() + "\">";
      body += "<text x=\"" + num(kLabelWidth - 6) + "\" y=\"" + num(y + kRowHeight - 2.5) +
              "\" text-anchor=\"end\" font-size=\"9\">" + xml_escape(p.text(1)) + "</text>";
      body += "<rect x=\"" + num(kLabelWidth) + "\" y=\"" + num(y) + "\" width=\"" + num(plot_width) + "\" height=\"" +
              num(kRowHeight - 1) + "\" fill=\"#f4f4f4\"/>";
      for (const ValueRun& r : timeline.columns[c]) {
        const bool positive = r.value > 0;
        body += "<rect class=\"" + std::string(positive ? "pos" : "neg") + "\" x=\"" +
                num(kLabelWidth + cell * static_cast<double>(r.frames.first)) + "\" y=\"" + num(y) + "\" width=\"" +
                num(cell * static_cast<double>(r.frames.length())) + "\" height=\"" + num(kRowHeight - 1) +
                "\" fill=\"" + (positive ? kPositive : kNegative) + "\"/>";
      }
      body += "</g>\n";
      y += kRowHeight;
    }
    body += "</g>\n";
  }

  // Time axis under the rows and above them (a picture of hundreds of rows
  // is read from its top): a tick each second (each 5 s past 20 s, and ten
  // times sparser for each tenfold past kMaxTicks ticks, so that the axis
  // stays short at any length and rate).
  const double seconds = static_cast<double>(frames) / options.fps;
  int64_t step = seconds > 20 ? 5 : 1;
  while (seconds / static_cast<double>(step) > kMaxTicks) step *= 10;
  const auto axis_line = [&](double at) {
    return "<line x1=\"" + num(kLabelWidth) + "\" y1=\"" + num(at) + "\" x2=\"" + num(kLabelWidth + plot_width) +
           "\" y2=\"" + num(at) + "\" stroke=\"#333\"/>\n";
  };
  const auto label = [&](double x, double at, int64_t s) {
    return "<text x=\"" + num(x) + "\" y=\"" + num(at) + "\" text-anchor=\"middle\">" + std::to_string(s) + " s</text>\n";
  };
  std::string axis = "<g class=\"axis\" font-size=\"10\">\n" + axis_line(y + 4);
  std::string top_axis = "<g class=\"axis-top\" font-size=\"10\">\n" + axis_line(rows_top - 4);
  for (int64_t s = 0; static_cast<double>(s) <= seconds; s += step) {
    const double x = kLabelWidth + cell * static_cast<double>(s) * options.fps;
    axis += "<line x1=\"" + num(x) + "\" y1=\"" + num(rows_top - 8) + "\" x2=\"" + num(x) + "\" y2=\"" + num(y + 8) +
            "\" stroke=\"#999\" stroke-width=\"0.5\"/>" + label(x, y + 19, s);
    top_axis += label(x, kTop + 8, s);
  }
  axis += "</g>\n";
  top_axis += "</g>\n";

  const double width = kLabelWidth + plot_width + 2 * kMargin, height = y + 30;
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    num(width) + "\" height=\"" + num(height) + "\" viewBox=\"0 0 " + num(width) + " " + num(height) +
                    "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + num(kMargin) + "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" + xml_escape(options.title) +
         "</text>\n";
  svg += "<text x=\"" + num(kMargin) + "\" y=\"38\" font-size=\"10\">" + std::to_string(frames) + " frames, " +
         num(seconds) + " s. <tspan fill=\"" + kPositive + "\">&#9632; +1</tspan>  <tspan fill=\"" + kNegative +
         "\">&#9632; -1</tspan>  blank: 0. Rows labelled with their +1 text." +
         (timeline.drawn_frames < frames ? " Drawn up to frame " + std::to_string(timeline.drawn_frames) +
                                               ": at most " + std::to_string(timeline.max_cells) + " cells are kept."
                                         : std::string()) +
         "</text>\n";
  return svg + top_axis + body + axis + "</svg>\n";
}

}  // namespace kpe
