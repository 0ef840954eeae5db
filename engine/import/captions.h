// Captions of imported motions. A caption file holds one caption per line,
// in HumanML3D's `texts/NAME.txt` form `caption#tokens#start#end` (only the
// part before the first '#' is the caption) or as plain text; MLD writes one
// such file beside each sample.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace kpe {

// The captions of one file, in order, blank lines skipped. Throws
// kpe::InputError naming the file when it cannot be read, or a line that a
// corpus cannot hold (caption_problem: not UTF-8, a NUL byte, over 16 KiB).
std::vector<std::string> read_caption_file(const std::filesystem::path& path);

// Where an import finds captions (--texts):
//   a folder: NAME.txt in it, NAME the motion's corpus name;
//   a file:   lines `NAME<TAB>caption`;
//   none:     the `.txt` beside the motion file with the same stem.
class CaptionSource {
 public:
  // Throws kpe::InputError for an unreadable --texts file or folder, or a
  // line of a --texts file without a tab or that read_caption_file refuses
  // (naming the line).
  explicit CaptionSource(const std::string& texts_option);

  // Every caption of the motion `name` read from `motion_path` (empty when
  // it has none).
  std::vector<std::string> captions(const std::string& name, const std::filesystem::path& motion_path) const;
  // The file captions() reads for that motion (whether or not it exists);
  // nullopt with a --texts file, which holds them all.
  std::optional<std::filesystem::path> caption_file(const std::string& name,
                                                    const std::filesystem::path& motion_path) const;

 private:
  std::optional<std::filesystem::path> folder_;
  std::optional<std::map<std::string, std::vector<std::string>>> table_;
};

}  // namespace kpe
