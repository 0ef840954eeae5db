// The viewer page's sources (host/view/viewer.html, viewer.css, viewer_scene.js,
// viewer_timeline.js, viewer.js),
// embedded at build time by cmake/KpeEmbedText.cmake.
#pragma once

#include <string_view>

namespace kpe {

std::string_view viewer_html();  // the template, with /*KPE_STYLE*/, /*KPE_DATA*/ and /*KPE_SCRIPT*/
std::string_view viewer_css();
// The script in three parts, put in this order: the scene, the timeline,
// the page that uses them.
std::string_view viewer_scene_js();
std::string_view viewer_timeline_js();
std::string_view viewer_js();

}  // namespace kpe
