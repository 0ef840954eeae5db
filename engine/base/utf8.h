// UTF-8 validation for the strings kpe reads and writes (sequence names,
// captions, attributes): h5py decodes them as UTF-8 (.asstr()), so a name
// that is not valid UTF-8 would break every reader of kpe's output.
#pragma once

#include <string_view>

namespace kpe {

// True when `text` is well-formed UTF-8: no stray continuation bytes,
// truncated sequences, overlong forms, surrogates or code points above
// U+10FFFF.
bool is_valid_utf8(std::string_view text);

}  // namespace kpe
