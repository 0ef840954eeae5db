#include "engine/import/captions.h"

#include "engine/base/corpus_text.h"
#include "engine/base/error.h"
#include "engine/base/text_lines.h"
#include "engine/io/whole_file.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;

// The most a caption file (or a --texts file) may hold: 256 MiB (a caption
// is a sentence, and a whole corpus's captions take megabytes). Read within
// read_whole_file's bounds: a /proc file, one that blocks or one over this
// is refused in one line naming it.
constexpr uint64_t kMaxCaptionFileBytes = uint64_t{256} << 20;

std::string trimmed(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> lines_of(const fs::path& path) {
  const std::string text = read_whole_file(path.string(), "caption file", kMaxCaptionFileBytes);
  std::vector<std::string> lines;
  for_each_line(text, [&](std::string_view line) {
    if (const std::string problem = caption_problem(line); !problem.empty())
      throw InputError(path.string() + ": line " + std::to_string(lines.size() + 1) + ": " + problem);
    lines.emplace_back(line);
  });
  return lines;
}

}  // namespace

std::vector<std::string> read_caption_file(const fs::path& path) {
  std::vector<std::string> captions;
  for (const std::string& line : lines_of(path)) {
    std::string caption = trimmed(line.substr(0, line.find('#')));
    if (!caption.empty()) captions.push_back(std::move(caption));
  }
  return captions;
}

CaptionSource::CaptionSource(const std::string& texts_option) {
  if (texts_option.empty()) return;
  std::error_code ec;
  if (fs::is_directory(texts_option, ec)) {
    folder_ = fs::path(texts_option);
    return;
  }
  if (!fs::is_regular_file(texts_option, ec)) throw InputError(texts_option + ": no such caption file or folder");
  std::map<std::string, std::vector<std::string>> table;
  const std::vector<std::string> lines = lines_of(texts_option);
  for (size_t n = 0; n < lines.size(); ++n) {
    if (trimmed(lines[n]).empty()) continue;
    const size_t tab = lines[n].find('\t');
    if (tab == std::string::npos)
      throw InputError(texts_option + ": line " + std::to_string(n + 1) + ": expected NAME<TAB>caption");
    std::string caption = trimmed(lines[n].substr(tab + 1));
    if (!caption.empty()) table[lines[n].substr(0, tab)].push_back(std::move(caption));
  }
  table_ = std::move(table);
}

std::vector<std::string> CaptionSource::captions(const std::string& name, const fs::path& motion_path) const {
  if (table_) {
    const auto it = table_->find(name);
    return it == table_->end() ? std::vector<std::string>{} : it->second;
  }
  const fs::path file = *caption_file(name, motion_path);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return {};
  return read_caption_file(file);
}

std::optional<fs::path> CaptionSource::caption_file(const std::string& name, const fs::path& motion_path) const {
  if (table_) return std::nullopt;
  return folder_ ? *folder_ / (name + ".txt") : fs::path(motion_path).replace_extension(".txt");
}

}  // namespace kpe
