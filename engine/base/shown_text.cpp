#include "engine/base/shown_text.h"

#include <cstdint>
#include <cstdio>

#include "engine/base/utf8.h"

namespace kpe {
namespace {

// Code points that are not controls in ASCII's sense but still break or
// reorder a line on a terminal: C1 controls (CSI U+009B starts an escape
// sequence on some), line and paragraph separators, and the bidirectional
// embeddings, overrides and isolates.
bool breaks_the_line(uint32_t code) {
  return (code >= 0x80 && code < 0xa0) || code == 0x2028 || code == 0x2029 ||
         (code >= 0x202a && code <= 0x202e) || (code >= 0x2066 && code <= 0x2069);
}

// Code points that print as nothing, so that two different tokens read the
// same ("expected 'HIERARCHY', found 'HIERARCHY'" for a byte order mark):
// zero-width spaces and joiners, direction marks, the word joiner and
// invisible operators, and U+FEFF (the byte order mark).
bool is_invisible(uint32_t code) {
  return (code >= 0x200b && code <= 0x200f) || (code >= 0x2060 && code <= 0x2064) || code == 0xfeff;
}

void append_hex(std::string& out, const char* format, uint32_t value) {
  char text[16];  // room for any uint32_t, which the compiler cannot rule out
  std::snprintf(text, sizeof text, format, value);
  out += text;
}

// Appends the escaped form of `text` up to about `limit` of its bytes and
// returns how many it took (text.size() when all). `quoted` also escapes the
// quote and the escape character.
size_t append_escaped(std::string& out, std::string_view text, size_t limit, bool quoted) {
  size_t i = 0;
  while (i < text.size() && i < limit) {
    uint32_t code;
    const int length = utf8_sequence_at(text, i, code);
    if (length == 0) {
      append_hex(out, "\\x%02x", static_cast<unsigned char>(text[i]));
      ++i;
      continue;
    }
    if (code == '\n') {
      out += "\\n";
    } else if (code == '\r') {
      out += "\\r";
    } else if (code == '\t') {
      out += "\\t";
    } else if (code < 0x20 || code == 0x7f) {
      append_hex(out, "\\x%02x", code);
    } else if (breaks_the_line(code) || is_invisible(code)) {
      append_hex(out, "\\u%04x", code);
    } else if (quoted && (code == '\\' || code == '\'')) {
      out += '\\';
      out += static_cast<char>(code);
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  return i;
}

std::string cut_marker(size_t bytes) { return "... (" + std::to_string(bytes) + " bytes)"; }

}  // namespace

std::string shown_text(std::string_view content) {
  std::string out = "'";
  const size_t taken = append_escaped(out, content, kShownTextBytes, true);
  out += '\'';
  if (taken < content.size()) out += cut_marker(content.size());
  return out;
}

std::string one_line(std::string_view message) {
  std::string out;
  const size_t taken = append_escaped(out, message, kOneLineBytes, false);
  if (taken < message.size()) out += cut_marker(message.size());
  return out;
}

}  // namespace kpe
