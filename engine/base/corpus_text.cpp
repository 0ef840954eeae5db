#include "engine/base/corpus_text.h"

#include "engine/base/utf8.h"

namespace kpe {

std::string corpus_text_problem(std::string_view text) {
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos)
    return "holds a NUL byte (at byte " + std::to_string(nul) + ")";
  if (!is_valid_utf8(text)) return "is not valid UTF-8";
  return {};
}

std::string caption_problem(std::string_view caption) {
  if (caption.size() > kMaxCaptionBytes)
    return "is " + std::to_string(caption.size()) + " bytes, over the " + std::to_string(kMaxCaptionBytes) +
           " a caption may hold";
  return corpus_text_problem(caption);
}

}  // namespace kpe
