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

}  // namespace kpe
