// An output must never replace an input: `-o corpus.h5 --force` on the
// corpus itself, or a spelling of it (./corpus.h5, a hard link, a symbolic
// link), would replace the data with the result of reading it. Files are
// compared by identity (device and inode), not by name.
#pragma once

#include <span>
#include <string>

namespace kpe {

// True when both paths exist and are the same file.
bool same_file(const std::string& a, const std::string& b);

// Throws OutputError "OUTPUT: is the input INPUT; kpe never writes over its
// input" when `output` is one of `inputs` (empty input paths are skipped).
// Commands call it with their inputs before any output is prepared.
void check_output_is_not_input(const std::string& output, std::span<const std::string> inputs);

}  // namespace kpe
