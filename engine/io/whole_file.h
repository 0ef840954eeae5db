// The whole of a small input read into memory (a prompt file, a caption
// file, a joint map, a BVH), with bounds on what reading it may cost. A path
// that names a regular file can still read forever or without end: /proc and
// /sys files are "regular files" of size 0 whose reads are generated (and
// /proc/kmsg blocks), and a file may grow while it is read. So the read
// refuses such file systems, never waits on a read (O_NONBLOCK), takes at
// most the file's size (a file that grows is taken up to `max_bytes`) and
// gives up after kWholeFileReadSeconds.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace kpe {

inline constexpr int kWholeFileReadSeconds = 60;

// The bytes of `path`, a `what` ("prompt file") of at most `max_bytes`.
// Throws InputError naming the path: check_stored_file's errors ("is a /proc
// file": also /sys, debugfs, tracefs, whose files are made as they are read),
// "blocks on read", "is N bytes; a WHAT is at most M", "cannot read (REASON)",
// "reading it took over 60 s".
std::string read_whole_file(const std::string& path, std::string_view what, uint64_t max_bytes);

}  // namespace kpe
