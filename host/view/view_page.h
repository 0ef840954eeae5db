// The viewer page of `kpe view` and kpe.view: one self-contained HTML file
// (host/view/viewer.html with viewer.css and viewer.js inline, the data as
// JSON in a <script type="application/json">), which loads nothing: its
// Content-Security-Policy allows no fetch of any kind.
#pragma once

#include <string>
#include <string_view>

#include "host/view/view_request.h"

namespace kpe {

// The page and what it embeds.
struct ViewPage {
  std::string html;
  int64_t sequences = 0, motions = 0, frames = 0;  // as ViewData's
};
ViewPage view_page(const ViewRequest& request);

// The page around `data_json` (view_data's json): the
// template with the style, the script and the data put in.
std::string view_page_of(std::string_view data_json);

// view_page written to `output` atomically, never over an existing file
// without `force` nor over an input (checked before the inputs are read);
// returns the page.
ViewPage write_view_page(const ViewRequest& request, const std::string& output, bool force);

}  // namespace kpe
