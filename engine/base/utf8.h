// UTF-8 validation for the strings kpe reads and writes (sequence names,
// captions, attributes): h5py decodes them as UTF-8 (.asstr()), so a name
// that is not valid UTF-8 would break every reader of kpe's output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace kpe {

// The length (1 to 4) of the well-formed UTF-8 sequence that starts at
// text[at], with its code point in `code`; 0 when the bytes there are not
// one: a stray continuation byte, a truncated sequence, an overlong form, a
// surrogate or a code point above U+10FFFF.
int utf8_sequence_at(std::string_view text, size_t at, uint32_t& code);

// True when `text` is well-formed UTF-8 throughout.
bool is_valid_utf8(std::string_view text);

}  // namespace kpe
