#include "host/import/npz_arrays.h"

#include <span>

#include "engine/base/shown_text.h"
#include "engine/io/npy.h"
#include "engine/io/zip_archive.h"

namespace kpe {
namespace {

bool numeric(const std::string& descr) {
  return descr.size() >= 2 && std::string_view("fiub").find(descr[1]) != std::string_view::npos;
}

}  // namespace

NamedArrays read_npz_arrays(const std::filesystem::path& path) {
  const ZipArchive zip(path);
  NamedArrays arrays;
  for (const std::string& member : zip.member_names()) {
    if (!member.ends_with(".npy")) continue;
    const std::vector<uint8_t> bytes = zip.read(member, kMaxNpzMemberBytes);
    const std::span<const std::byte> view(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
    const std::string where = path.string() + ": member " + shown_text(member);
    MemoryByteReader header_reader(view, where);
    if (!numeric(read_npy_header(header_reader).descr)) continue;
    MemoryByteReader reader(view, where);
    NpyArray<double> a = read_npy<double>(reader);
    arrays[member.substr(0, member.size() - 4)] = Array{std::move(a.shape), std::move(a.data)};
  }
  return arrays;
}

}  // namespace kpe
