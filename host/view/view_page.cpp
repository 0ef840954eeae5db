#include "host/view/view_page.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string_view>

#include "host/hdf5/same_file.h"
#include "host/hdf5/atomic_output.h"
#include "host/view/view_data.h"
#include "host/view/viewer_assets.h"

namespace kpe {

std::string view_page_of(std::string_view data_json) {
  // Every marker is found before any content is put in, and they are filled
  // from the last one back, so that no content (the data least of all) is
  // taken for a marker and the earlier offsets stay.
  std::string page(viewer_html());
  const std::string script = std::string(viewer_scene_js()) + "\n" + std::string(viewer_timeline_js()) + "\n" +
                             std::string(viewer_js());
  struct Part {
    std::string_view marker, content;
    size_t at = std::string::npos;
  };
  std::array<Part, 3> parts{{{"/*KPE_STYLE*/", viewer_css()}, {"/*KPE_DATA*/", data_json}, {"/*KPE_SCRIPT*/", script}}};
  for (Part& p : parts) {
    p.at = page.find(p.marker);
    if (p.at == std::string::npos) throw std::logic_error("viewer.html lacks " + std::string(p.marker));
  }
  std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.at > b.at; });
  for (const Part& p : parts) page.replace(p.at, p.marker.size(), p.content);
  return page;
}

ViewPage view_page(const ViewRequest& request) {
  const ViewData data = view_data(request);
  return {view_page_of(data.json), data.sequences, data.motions, data.frames};
}

ViewPage write_view_page(const ViewRequest& request, const std::string& output, bool force) {
  const std::array<std::string, 2> inputs{request.input, request.compare};
  check_output_is_not_input(output, std::span(inputs.data(), request.compare.empty() ? 1 : 2));
  ViewPage page = view_page(request);
  write_text_output(output, page.html, force);
  return page;
}

}  // namespace kpe
