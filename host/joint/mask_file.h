// Mask files of `kpe interpolate --mask FILE`: which frames of a corpus are
// unknown, over the corpus's own (source) frames.
//   /mask   any integer type [F]   1: the frame is masked (to interpolate), 0: known;
//                                  F = the corpus's /joints frames, in its order
//   /names  strings [N]            optional: when present, the corpus's names in order
// (docs/file-layouts.md "Interpolation masks"). Every problem is an
// InputError naming the file and the item.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace kpe {

// masked [offsets.back()] of the corpus with `offsets` and `names`. A
// sequence with every frame masked is refused (nothing to interpolate from).
std::vector<uint8_t> read_mask_file(const std::string& path, std::span<const int64_t> offsets,
                                    std::span<const std::string> names, const std::string& corpus);

// Throws InputError "CONTEXT: sequence 'NAME' has every frame masked" for the first such sequence.
void check_some_frame_known(std::span<const uint8_t> masked, std::span<const int64_t> offsets,
                            std::span<const std::string> names, const std::string& context);

}  // namespace kpe
