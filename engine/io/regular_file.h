// The check every input file passes before it is opened: it must exist and
// be a regular file. A FIFO or character device would block a reader (or
// libhdf5) forever, and a folder is a mistake worth naming.
#pragma once

#include <string>

namespace kpe {

// Throws InputError "PATH: no such file", "PATH: is a folder, not a file" or
// "PATH: not a regular file (a FIFO)" (socket, block or character device).
// Symbolic links are followed.
void check_regular_file(const std::string& path);

// check_regular_file, and a file whose content is stored: a file on /proc,
// /sys, debugfs or tracefs is a "regular file" whose reads are made as they
// happen (its size is 0, /proc/kmsg blocks, others never end), refused with
// "PATH: is a /proc file (made as it is read, not stored)". For inputs read
// to their end; the CLI's validators keep check_regular_file alone.
void check_stored_file(const std::string& path);

}  // namespace kpe
