#include "engine/base/utf8.h"

namespace kpe {

int utf8_sequence_at(std::string_view text, size_t at, uint32_t& code) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data()) + at;
  const size_t left = text.size() - at;
  const unsigned char lead = s[0];
  if (lead < 0x80) return code = lead, 1;
  // Length and the smallest code point a sequence of that length may
  // encode (anything below is an overlong form).
  int length;
  uint32_t minimum;
  if ((lead & 0xe0) == 0xc0) {
    length = 2, code = lead & 0x1f, minimum = 0x80;
  } else if ((lead & 0xf0) == 0xe0) {
    length = 3, code = lead & 0x0f, minimum = 0x800;
  } else if ((lead & 0xf8) == 0xf0) {
    length = 4, code = lead & 0x07, minimum = 0x10000;
  } else {
    return 0;
  }
  if (left < static_cast<size_t>(length)) return 0;
  for (int k = 1; k < length; ++k) {
    if ((s[k] & 0xc0) != 0x80) return 0;
    code = (code << 6) | (s[k] & 0x3f);
  }
  if (code < minimum || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return length;
}

bool is_valid_utf8(std::string_view text) {
  uint32_t code;
  for (size_t i = 0; i < text.size();) {
    const int length = utf8_sequence_at(text, i, code);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

}  // namespace kpe
