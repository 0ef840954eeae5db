#include "engine/import/bvh_parser.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"
#include "engine/base/number_text.h"
#include "engine/base/shown_text.h"
#include "engine/io/whole_file.h"
#include "engine/motion/readable_rates.h"

namespace kpe {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Whether `p` ends a line: "\n", or a "\r" not followed by "\n" (old Mac
// line ends); the "\r" of a "\r\n" is not, its "\n" is.
bool ends_line(const char* p, const char* end) {
  return *p == '\n' || (*p == '\r' && (p + 1 == end || p[1] != '\n'));
}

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
    const int64_t line = line_;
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
    while (pos_ < text_.size() && !ends_line(at(pos_), end())) ++pos_;
    if (pos_ < text_.size()) ++pos_, ++line_;
  }

  [[noreturn]] void fail(const std::string& problem) const { fail_at(token_line_, problem); }
  [[noreturn]] void fail_at(int64_t line, const std::string& problem) const {
    throw InputError(std::string(file_) + ":" + std::to_string(line) + ": " + problem);
  }

  // A token as an error line shows it; an empty one is the end of the text.
  static std::string shown_token(std::string_view token) {
    return token.empty() ? "end of file" : shown_text(token);
  }

  std::string_view text() const { return text_; }
  size_t pos() const { return pos_; }
  int64_t line() const { return line_; }

 private:
  const char* at(size_t pos) const { return text_.data() + pos; }
  const char* end() const { return text_.data() + text_.size(); }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (ends_line(at(pos_), end())) ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::string_view file_;
  size_t pos_ = 0;
  int64_t line_ = 1;
  int64_t token_line_ = 1;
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

// The hierarchy, iteratively: a file nested 40,000 joints deep must not
// take 40,000 stack frames. `open_` holds the joints whose '}' is to come.
class HierarchyParser {
 public:
  HierarchyParser(Tokens& tokens, BvhMotion& motion) : tokens_(tokens), motion_(motion) {}

  void parse() {
    tokens_.expect("HIERARCHY", "file start");
    while (tokens_.peek() == "ROOT") {
      tokens_.next();
      open_joint(-1);
      joint_bodies();
    }
    if (motion_.joints.empty()) {
      tokens_.next();
      tokens_.fail("empty hierarchy (no ROOT joint)");
    }
  }

 private:
  std::string item_of(int joint) const { return "joint " + shown_text(motion_.joints[joint].name); }

  // A joint's name, '{', OFFSET and CHANNELS; its children and '}' follow.
  void open_joint(int parent) {
    const std::string_view name = tokens_.next();
    if (name.empty() || name == "{") tokens_.fail("joint without a name");
    // A NUL would cut the name wherever it is shown or matched as a C string
    // (joint maps, error lines), so two joints could read as one.
    if (name.find('\0') != std::string_view::npos)
      tokens_.fail("joint name " + shown_text(name) + " holds a NUL byte");
    const int self = new_joint();
    BvhJoint& j = motion_.joints[self];
    j.name = name;
    j.parent = parent;
    const std::string item = item_of(self);
    tokens_.expect("{", item);
    offset(self, item);
    tokens_.expect("CHANNELS", item);
    channels(self, item);
    open_.push_back(self);
  }

  // The children and '}' of the open joints, until the ROOT's '}'.
  void joint_bodies() {
    while (!open_.empty()) {
      const int self = open_.back();
      const std::string_view keyword = tokens_.next();
      if (keyword == "}") {
        open_.pop_back();
      } else if (keyword == "JOINT") {
        open_joint(self);
      } else if (keyword == "End") {
        tokens_.expect("Site", item_of(self));
        end_site(self);
      } else {
        tokens_.fail(item_of(self) + ": unknown keyword " + Tokens::shown_token(keyword));
      }
    }
  }

  // Joints are indexed by int (parents, slots): a hierarchy of more than
  // INT_MAX joints (a file of tens of GB) is refused, not wrapped.
  int new_joint() {
    const std::optional<int> self = checked_int(static_cast<int64_t>(motion_.joints.size()));
    if (!self || *self == std::numeric_limits<int>::max()) tokens_.fail("more joints than kpe can index");
    motion_.joints.emplace_back();
    return *self;
  }

  void end_site(int parent) {
    const std::string item = "End Site of " + shown_text(motion_.joints[parent].name);
    const int self = new_joint();
    BvhJoint& site = motion_.joints[self];
    site.name = motion_.joints[parent].name + "_End";
    site.parent = parent;
    site.end_site = true;
    site.first_column = motion_.columns;
    tokens_.expect("{", item);
    offset(self, item);
    tokens_.expect("}", item);
  }

  void offset(int joint, const std::string& item) {
    tokens_.expect("OFFSET", item);
    for (float& v : motion_.joints[joint].offset) v = static_cast<float>(tokens_.number(item + " OFFSET"));
  }

  // 3 rotations, or 3 positions and 3 rotations, each axis once, any order.
  void channels(int joint, const std::string& item) {
    const int64_t n = tokens_.count(item + " CHANNELS");
    const int64_t line = tokens_.line();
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
    if (__builtin_add_overflow(motion_.columns, static_cast<int>(n), &motion_.columns))
      tokens_.fail_at(line, item + ": more channels than kpe can index");
  }

  Tokens& tokens_;
  BvhMotion& motion_;
  std::vector<int> open_;
};

// The frame lines after `Frame Time:`: exactly `frames` lines of `columns`
// numbers; blank lines are skipped.
void parse_frames(Tokens& tokens, BvhMotion& motion, std::string_view file, int64_t frames_line) {
  const std::string_view text = tokens.text();
  const char* p = text.data() + tokens.pos();
  const char* const end = text.data() + text.size();
  int64_t line = tokens.line();
  const size_t columns = static_cast<size_t>(motion.columns);
  auto fail = [&](const std::string& problem) -> void {
    throw InputError(std::string(file) + ":" + std::to_string(line) + ": " + problem);
  };
  // Every frame line takes at least one byte: a count beyond the bytes left
  // (or whose values overflow a size) is refused before anything is sized
  // from it. Below that, every value takes at least two bytes, so no more is
  // reserved than the text can hold, and a short file reads as truncated.
  const auto bytes_left = static_cast<uint64_t>(end - p);
  const std::optional<uint64_t> declared = checked_product({static_cast<uint64_t>(motion.frames), columns});
  if (!declared || static_cast<uint64_t>(motion.frames) > bytes_left)
    tokens.fail_at(frames_line, "Frames: " + std::to_string(motion.frames) + " is more frames than the " +
                                    std::to_string(bytes_left) + " bytes after it can hold");
  motion.values.reserve(std::min(*declared, bytes_left / 2 + 1));
  for (int64_t t = 0; t < motion.frames; ++t) {
    size_t count = 0;
    for (;;) {  // one line; blank lines do not count as frames
      while (p != end && (*p == ' ' || *p == '\t' || (*p == '\r' && !ends_line(p, end)))) ++p;
      if (p == end || ends_line(p, end)) {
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
      motion.values.push_back(v);
      ++count;
      p = next;
    }
    if (count == 0)
      fail("truncated: " + std::to_string(t) + " frame lines of the " + std::to_string(motion.frames) +
           " that Frames: declares");
    if (count != columns)
      fail("frame " + std::to_string(t) + " has " + std::to_string(count) + " values, expected " +
           std::to_string(columns));
    if (p != end) ++p, ++line;
  }
  while (p != end && is_space(*p)) {
    if (ends_line(p, end)) ++line;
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
  // A UTF-8 byte order mark, as some Windows editors write, is not content.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  BvhMotion motion;
  Tokens tokens(text, file);
  HierarchyParser(tokens, motion).parse();
  tokens.expect("MOTION", "after the hierarchy");
  tokens.expect("Frames:", "MOTION");
  motion.frames = tokens.count("Frames:");
  const int64_t frames_line = tokens.line();
  tokens.expect("Frame", "MOTION");
  tokens.expect("Time:", "MOTION");
  // As written: a number token (from_chars read all of it) holds nothing
  // to escape, and a subnormal's digits survive.
  const std::string written(tokens.peek());
  const double frame_time = tokens.number("Frame Time:");
  if (!(frame_time > 0.0)) tokens.fail("Frame Time: " + written + " is not positive");
  motion.frame_time = frame_time;
  motion.fps = fps_from_frame_time(frame_time);
  if (!is_readable_fps(motion.fps))
    tokens.fail("Frame Time: " + written + " s is " + number_text(motion.fps) +
                " frames per second, outside the " + number_text(kMinReadableFps) + " to " + number_text(kMaxReadableFps) +
                " kpe reads");
  tokens.next_line();
  parse_frames(tokens, motion, file, frames_line);
  return motion;
}

BvhMotion read_bvh(const std::filesystem::path& path) {
  return parse_bvh(read_whole_file(path.string(), "BVH file", kMaxBvhFileBytes), path.string());
}

}  // namespace kpe
