#include "engine/import/bvh_parser.h"

#include <charconv>
#include <cmath>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/io/whole_file.h"

namespace kpe {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Parses one number at [p, end), accepting a leading '+' that from_chars
// does not. Returns the end of the number, or nullptr when there is none.
template <typename T>
const char* parse_number(const char* p, const char* end, T& value) {
  if (p != end && *p == '+') ++p;
  const auto [next, ec] = std::from_chars(p, end, value);
  return ec == std::errc() ? next : nullptr;
}

// Whitespace-separated tokens of the hierarchy, with the line each starts on.
class Tokens {
 public:
  Tokens(std::string_view text, std::string_view file) : text_(text), file_(file) {}

  std::string_view next() {
    skip_space();
    const size_t start = pos_;
    token_line_ = line_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  std::string_view peek() {
    const size_t pos = pos_;
    const int line = line_;
    const std::string_view token = next();
    pos_ = pos;
    line_ = line;
    return token;
  }
  void expect(std::string_view keyword, std::string_view where) {
    const std::string_view token = next();
    if (token != keyword)
      fail(std::string(where) + ": expected '" + std::string(keyword) + "', found " + shown_token(token));
  }
  double number(std::string_view item) {
    const std::string_view token = next();
    double value = 0.0;
    if (parse_number(token.data(), token.data() + token.size(), value) != token.data() + token.size())
      fail(std::string(item) + ": " + shown_token(token) + " is not a number");
    if (!std::isfinite(value)) fail(std::string(item) + ": non-finite value " + shown_token(token));
    return value;
  }
  int64_t count(std::string_view item) {
    const std::string_view token = next();
    int64_t value = 0;
    const auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || p != token.data() + token.size() || value < 0)
      fail(std::string(item) + ": " + shown_token(token) + " is not a count");
    return value;
  }
  // Moves to the start of the line after the current one.
  void next_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) ++pos_, ++line_;
  }

  [[noreturn]] void fail(const std::string& problem) const { fail_at(token_line_, problem); }
  [[noreturn]] void fail_at(int line, const std::string& problem) const {
    throw InputError(std::string(file_) + ":" + std::to_string(line) + ": " + problem);
  }

  // A token as an error line shows it; an empty one is the end of the text.
  static std::string shown_token(std::string_view token) {
    return token.empty() ? "end of file" : shown_text(token);
  }

  std::string_view text() const { return text_; }
  size_t pos() const { return pos_; }
  int line() const { return line_; }

 private:
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::string_view file_;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

bool channel_from_name(std::string_view name, BvhChannel& channel) {
  static constexpr std::pair<std::string_view, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::x_position}, {"Yposition", BvhChannel::y_position},
      {"Zposition", BvhChannel::z_position}, {"Xrotation", BvhChannel::x_rotation},
      {"Yrotation", BvhChannel::y_rotation}, {"Zrotation", BvhChannel::z_rotation}};
  for (const auto& [n, c] : kNames)
    if (n == name) return channel = c, true;
  return false;
}

class HierarchyParser {
 public:
  HierarchyParser(Tokens& tokens, BvhMotion& motion) : tokens_(tokens), motion_(motion) {}

  void parse() {
    tokens_.expect("HIERARCHY", "file start");
    while (tokens_.peek() == "ROOT") {
      tokens_.next();
      joint(-1);
    }
    if (motion_.joints.empty()) {
      tokens_.next();
      tokens_.fail("empty hierarchy (no ROOT joint)");
    }
  }

 private:
  void joint(int parent) {
    const std::string_view name = tokens_.next();
    if (name.empty() || name == "{") tokens_.fail("joint without a name");
    const int self = static_cast<int>(motion_.joints.size());
    BvhJoint j;
    j.name = name;
    j.parent = parent;
    motion_.joints.push_back(std::move(j));
    const std::string item = "joint " + shown_text(name);
    tokens_.expect("{", item);
    offset(self, item);
    tokens_.expect("CHANNELS", item);
    channels(self, item);
    for (;;) {
      const std::string_view keyword = tokens_.next();
      if (keyword == "}") return;
      if (keyword == "JOINT") {
        joint(self);
      } else if (keyword == "End") {
        tokens_.expect("Site", item);
        end_site(self);
      } else {
        tokens_.fail(item + ": unknown keyword " + Tokens::shown_token(keyword));
      }
    }
  }

  void end_site(int parent) {
    const std::string item = "End Site of " + shown_text(motion_.joints[parent].name);
    BvhJoint site;
    site.name = motion_.joints[parent].name + "_End";
    site.parent = parent;
    site.end_site = true;
    site.first_column = motion_.columns;
    motion_.joints.push_back(std::move(site));
    tokens_.expect("{", item);
    offset(static_cast<int>(motion_.joints.size()) - 1, item);
    tokens_.expect("}", item);
  }

  void offset(int joint, const std::string& item) {
    tokens_.expect("OFFSET", item);
    for (float& v : motion_.joints[joint].offset) v = static_cast<float>(tokens_.number(item + " OFFSET"));
  }

  // 3 rotations, or 3 positions and 3 rotations, each axis once, any order.
  void channels(int joint, const std::string& item) {
    const int64_t n = tokens_.count(item + " CHANNELS");
    const int line = tokens_.line();
    if (n != 3 && n != 6)
      tokens_.fail(item + ": CHANNELS " + std::to_string(n) + " (expected 3 rotations or 6 positions and rotations)");
    BvhJoint& j = motion_.joints[joint];
    int seen = 0;  // bit per BvhChannel
    for (int64_t i = 0; i < n; ++i) {
      BvhChannel c;
      const std::string_view name = tokens_.next();
      if (!channel_from_name(name, c))
        tokens_.fail(item + ": CHANNELS " + std::to_string(n) + " lists " + std::to_string(i) +
                     " channels, then " + Tokens::shown_token(name));
      const int bit = 1 << static_cast<int>(c);
      if (seen & bit) tokens_.fail(item + ": channel " + shown_text(name) + " repeated");
      seen |= bit;
      j.channels.push_back(c);
    }
    const int rotations = 0b111000, positions = 0b000111;
    if ((seen & rotations) != rotations || (n == 6 && (seen & positions) != positions))
      tokens_.fail_at(line, item + ": CHANNELS " + std::to_string(n) +
                                " must hold X, Y and Z rotations" + (n == 6 ? " and positions" : ""));
    j.first_column = motion_.columns;
    motion_.columns += static_cast<int>(n);
  }

  Tokens& tokens_;
  BvhMotion& motion_;
};

// The frame lines after `Frame Time:`: exactly `frames` lines of `columns`
// numbers; blank lines are skipped.
void parse_frames(Tokens& tokens, BvhMotion& motion, std::string_view file) {
  const std::string_view text = tokens.text();
  const char* p = text.data() + tokens.pos();
  const char* const end = text.data() + text.size();
  int line = tokens.line();
  const size_t columns = static_cast<size_t>(motion.columns);
  // Every value takes at least two characters, so a count that the text cannot
  // hold is reported as truncation, not allocated.
  const size_t declared = static_cast<size_t>(motion.frames) * columns;
  motion.values.resize(std::min(declared, static_cast<size_t>(end - p) / 2 + 1));
  float* out = motion.values.data();
  auto fail = [&](const std::string& problem) -> void {
    throw InputError(std::string(file) + ":" + std::to_string(line) + ": " + problem);
  };
  for (int64_t t = 0; t < motion.frames; ++t) {
    size_t count = 0;
    for (;;) {  // one line; blank lines do not count as frames
      while (p != end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (p == end || *p == '\n') {
        if (count != 0 || p == end) break;
        ++p, ++line;
        continue;
      }
      float v;
      const char* next = parse_number(p, end, v);
      if (next == nullptr || (next != end && !is_space(*next))) {
        const char* token_end = p;
        while (token_end != end && !is_space(*token_end)) ++token_end;
        fail("frame " + std::to_string(t) + ": " + shown_text(std::string_view(p, token_end - p)) + " is not a number");
      }
      if (!std::isfinite(v))
        fail("frame " + std::to_string(t) + ": non-finite value " + shown_text(std::string_view(p, next - p)) + " in column " +
             std::to_string(count));
      if (count == columns)
        fail("frame " + std::to_string(t) + " has more than the " + std::to_string(columns) +
             " values the hierarchy's channels need");
      out[count++] = v;
      p = next;
    }
    if (count == 0)
      fail("truncated: " + std::to_string(t) + " frame lines of the " + std::to_string(motion.frames) +
           " that Frames: declares");
    if (count != columns)
      fail("frame " + std::to_string(t) + " has " + std::to_string(count) + " values, expected " +
           std::to_string(columns));
    out += columns;
    if (p != end) ++p, ++line;
  }
  while (p != end && is_space(*p)) {
    if (*p == '\n') ++line;
    ++p;
  }
  if (p != end) fail("more frame lines than the " + std::to_string(motion.frames) + " that Frames: declares");
}

}  // namespace

std::vector<std::string> BvhMotion::joint_names() const {
  std::vector<std::string> names;
  names.reserve(joints.size());
  for (const BvhJoint& j : joints) names.push_back(j.name);
  return names;
}

double fps_from_frame_time(double frame_time) {
  const double fps = 1.0 / frame_time;
  const double whole = std::round(fps);
  return std::fabs(fps - whole) <= 1e-4 * whole ? whole : fps;
}

BvhMotion parse_bvh(std::string_view text, std::string_view file) {
  BvhMotion motion;
  Tokens tokens(text, file);
  HierarchyParser(tokens, motion).parse();
  tokens.expect("MOTION", "after the hierarchy");
  tokens.expect("Frames:", "MOTION");
  motion.frames = tokens.count("Frames:");
  tokens.expect("Frame", "MOTION");
  tokens.expect("Time:", "MOTION");
  const double frame_time = tokens.number("Frame Time:");
  if (!(frame_time > 0.0)) tokens.fail("Frame Time: " + std::to_string(frame_time) + " is not positive");
  motion.frame_time = frame_time;
  motion.fps = fps_from_frame_time(frame_time);
  tokens.next_line();
  parse_frames(tokens, motion, file);
  return motion;
}

BvhMotion read_bvh(const std::filesystem::path& path) {
  return parse_bvh(read_whole_file(path.string(), "BVH file", kMaxBvhFileBytes), path.string());
}

}  // namespace kpe
