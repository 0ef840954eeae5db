// Where `kpe export` writes each sequence: DIR/NAME.EXT, a name's slashes
// making subfolders (bandai-namco/dataset-1_walk_001 ->
// DIR/bandai-namco/dataset-1_walk_001.bvh). A name is file content, so a name
// that would leave DIR or make an odd path is refused: an absolute name, an
// empty, "." or ".." component, a backslash, a control character; and a
// folder on the way that is a symbolic link or not a folder.
#pragma once

#include <filesystem>
#include <string>

namespace kpe {

// DIR/NAME.EXT, or InputError "CORPUS: sequence 'NAME': PROBLEM" naming what
// is wrong with the name as a path.
std::filesystem::path export_path(const std::string& corpus, const std::filesystem::path& dir,
                                  const std::string& name, const std::string& extension);

// Creates the folders between `dir` and `file` (dir itself included),
// refusing (OutputError) a component that exists as a symbolic link or as
// anything but a folder.
void make_export_folders(const std::filesystem::path& dir, const std::filesystem::path& file);

}  // namespace kpe
