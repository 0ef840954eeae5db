// The data the viewer page embeds: the sequences shown, each with its
// joints, phrase timeline and description (and those of the compared
// corpus), as JSON. Which sequences: the names asked for, or the first
// max_sequences; all within max_frames KP frames and max_cells cells.
#pragma once

#include <cstdint>
#include <string>

#include "host/view/view_request.h"

namespace kpe {

// Errors (before anything is written): a file that is not a motion corpus
// (a KP file holds no joints), a name the input or the compared corpus
// lacks (closest_names.h's line), limits below their minimum.
struct ViewData {
  std::string json;            // script_safe_json of the page's data
  int64_t sequences = 0;       // in the input
  int64_t motions = 0;         // embedded
  int64_t frames = 0;          // KP frames embedded, both corpora counted
};
ViewData view_data(const ViewRequest& request);

// `json` made safe inside an HTML <script> element: '<', '>', '&' and the
// line separators U+2028, U+2029 as \u escapes, which can only occur inside
// JSON strings, so that the text parses to the same value and no name can
// close the element ("</script>") or open a comment ("<!--").
std::string script_safe_json(std::string_view json);

}  // namespace kpe
