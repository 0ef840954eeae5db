// The lines of a text held in memory, as std::getline splits a stream: at
// each '\n', a last line without one counted when it is not empty. Views
// into the text, one at a time, so that a file of millions of short lines
// costs its bytes and no table of lines.
#pragma once

#include <string_view>

namespace kpe {

// Calls f(line) for each line in order, without its '\n' (a '\r' before it
// is kept: callers that accept CRLF strip it).
template <class F>
void for_each_line(std::string_view text, F&& f) {
  while (!text.empty()) {
    const size_t end = text.find('\n');
    if (end == std::string_view::npos) {
      f(text);
      return;
    }
    f(text.substr(0, end));
    text.remove_prefix(end + 1);
  }
}

}  // namespace kpe
