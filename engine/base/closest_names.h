// The names a user probably meant when the one given is not there
// (`describe --name kick_normal_001` for "bandai-namco/dataset-1_kick_normal_001"):
// for an error line's "did you mean ...?".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace kpe {

// The error line for a sequence name `file` lacks: "FILE: no sequence
// 'NAME'; did you mean 'A' or 'B'? (`kpe info --names FILE` lists its N
// names)".
std::string no_such_sequence(const std::string& file, const std::vector<std::string>& names, const std::string& name);

// At most `at_most` of `names`, best first: those ending in `wanted`, then
// those holding it, in file order; when none does, the nearest within a
// typo's edit distance of it (at most max(2, |wanted| / 4) insertions,
// deletions and substitutions), ties in file order. Time: linear in the
// names' bytes, and a
// Levenshtein table only for names whose length is within that distance.
std::vector<std::string> closest_names(const std::vector<std::string>& names, std::string_view wanted,
                                       size_t at_most = 3);

// "; did you mean 'A', 'B' or 'C'?" for an error line, from closest_names
// (shown_text quotes each); empty when none is near.
std::string did_you_mean(const std::vector<std::string>& near);

}  // namespace kpe
