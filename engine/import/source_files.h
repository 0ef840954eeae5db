// The files an import reads: SOURCE arguments (files or folders) walked
// recursively in sorted order, each with the motion name it gets in the
// corpus.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace kpe {

struct SourceFile {
  std::filesystem::path path;
  // Path relative to its SOURCE folder without the extension, '/'-separated
  // ("walk/01_01"); the file name without extension for a file SOURCE.
  std::string name;
  bool from_folder = false;  // found by walking a SOURCE folder
};

// The extension in lower case, with the dot: ".bvh" for "Walk.BVH".
std::string lower_extension(const std::filesystem::path& path);

// Every regular file under the sources whose extension (lower case, with the
// dot) is in `extensions`; a SOURCE given as a file is taken whatever its
// extension. Folders are walked in byte order of their relative paths, so an
// import of the same tree always lists the same files in the same order.
// Throws kpe::InputError naming a SOURCE that does not exist, cannot be
// read, or is neither a folder nor a regular file (a FIFO would block).
std::vector<SourceFile> list_source_files(std::span<const std::string> sources,
                                          std::span<const std::string> extensions);

}  // namespace kpe
