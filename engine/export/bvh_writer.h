// BVH text of a BvhMotion: the HIERARCHY (ROOT, JOINT, End Site, OFFSET,
// CHANNELS, two spaces of indent per level) and the MOTION block (Frames,
// Frame Time, one line of channel values per frame). Numbers are written in
// the shortest form that reads back as the same float32, so that
// parse_bvh(bvh_text(m)) holds exactly m's offsets and values.
#pragma once

#include <string>

#include "engine/import/bvh_parser.h"

namespace kpe {

std::string bvh_text(const BvhMotion& motion);

}  // namespace kpe
