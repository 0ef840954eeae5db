// Input content in error lines. An error line is one line on a terminal,
// and what a file holds (a token, a name, a header field) must not change
// that: a raw newline would split the line, an escape sequence (ESC [ 2 J)
// would drive the terminal, bytes that are not UTF-8 would garble it, and a
// 50 MB token would bury it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace kpe {

// Content bytes shown before the rest is cut.
constexpr size_t kShownTextBytes = 120;

// `content` quoted for an error line: 'Hips'. Inside the quotes
//   \n \r \t                   for those controls,
//   \xNN                       for the other C0 controls, DEL and every byte
//                              that is not part of well-formed UTF-8,
//   \u0085 \u2028 \u202e ...   for code points that are controls in UTF-8 (C1),
//                              line and paragraph separators, the
//                              direction overrides that reorder a line, and
//                              those that print as nothing (\u200b, \ufeff),
//   \\ \'                      for the escape character and the quote,
// and printable UTF-8 as it is. Content longer than kShownTextBytes ends
// after them, at a character boundary: 'AAAA'... (1048576 bytes).
std::string shown_text(std::string_view content);

// `message` as an error line prints it: the same escapes (but for \\ and \',
// so that a message built with shown_text reads unchanged) and cut after
// kOneLineBytes. The last guard where kpe prints errors, for input content
// that reached a message unquoted (a path is input content too).
constexpr size_t kOneLineBytes = 16384;
std::string one_line(std::string_view message);

}  // namespace kpe
