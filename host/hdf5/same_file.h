// An output must never replace an input: `-o corpus.h5 --force` on the
// corpus itself, or a spelling of it (./corpus.h5, a hard link, a symbolic
// link), would replace the data with the result of reading it. Files are
// compared by identity (device and inode), not by name.
#pragma once

#include <span>
#include <string>
#include <utility>

namespace kpe {

// True when both paths exist and are the same file.
bool same_file(const std::string& a, const std::string& b);

// Throws OutputError "OUTPUT: is the input INPUT; kpe never writes over its
// input" when `output` is one of `inputs` (empty input paths are skipped).
// Commands call it with their inputs before any output is prepared.
void check_output_is_not_input(const std::string& output, std::span<const std::string> inputs);

// True when `a` and `b` name one file: the same existing file, or, for an
// output not written yet, the same place once ".", ".." and the symbolic
// links of its existing part are resolved.
bool same_path(const std::string& a, const std::string& b);

// Throws a usage Error "OPTION2 PATH2: is also the output of OPTION1 (PATH1);
// each output needs a file of its own" when two of `outputs` ({option, path};
// empty paths skipped) name one file: the second would replace the first.
// Commands call it before any output is prepared.
void check_distinct_outputs(std::span<const std::pair<std::string, std::string>> outputs);

}  // namespace kpe
