// Text a corpus stores: sequence names and captions. HDF5 keeps them as
// NUL-terminated strings that every reader decodes as UTF-8 (h5py's
// .asstr()), so a NUL byte would cut one silently (two names would become
// one) and bytes that are not UTF-8 would make `extract` and `kpg eval`
// refuse the corpus later. Both are refused where the text comes in.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace kpe {

// The longest caption an import accepts (an MDM prompt, a line of a caption
// file). HumanML3D's are a few hundred bytes, their lines with tokens under
// a kilobyte; the bound keeps a caption that a file repeats (one memoised
// prompt referenced by every sample, one caption file beside an archive of
// many motions) from multiplying into a corpus many times the input.
inline constexpr size_t kMaxCaptionBytes = 16 * 1024;

// Why `text` cannot be stored as a name or caption: "holds a NUL byte (at
// byte N)" or "is not valid UTF-8"; empty when it can.
std::string corpus_text_problem(std::string_view text);

// corpus_text_problem, or "is N bytes, over the 16384 a caption may hold".
std::string caption_problem(std::string_view caption);

}  // namespace kpe
