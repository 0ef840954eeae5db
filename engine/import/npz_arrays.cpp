#include "engine/import/npz_arrays.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"
#include "engine/base/format_bytes.h"
#include "engine/base/shown_text.h"
#include "engine/io/npy.h"
#include "engine/io/zip_archive.h"

namespace kpe {
namespace {

bool numeric(const std::string& descr) {
  return descr.size() >= 2 && std::string_view("fiub").find(descr[1]) != std::string_view::npos;
}

}  // namespace

uint64_t npz_inflation_budget(uint64_t archive_bytes) {
  const uint64_t scaled =
      checked_product({archive_bytes, kNpzInflationRatio}).value_or(std::numeric_limits<uint64_t>::max());
  return std::max(scaled, kNpzInflationFloorBytes);
}

template <class T>
void read_npz_members(const std::filesystem::path& path,
                      const std::function<void(std::string name, NpyArray<T> array)>& take) {
  const ZipArchive zip(path);
  const uint64_t archive_bytes = std::filesystem::file_size(path);
  const uint64_t budget = npz_inflation_budget(archive_bytes);
  uint64_t inflated = 0;  // by the members before
  // In name order, each name once (a crafted zip may repeat one; the first
  // is the one a name finds), so that sequences come in a stable order.
  std::vector<std::string> members = zip.member_names();
  std::sort(members.begin(), members.end());
  members.erase(std::unique(members.begin(), members.end()), members.end());
  for (const std::string& member : members) {
    if (!member.ends_with(".npy")) continue;
    const uint64_t size = zip.member_size(member);
    if (size > budget - inflated)
      throw InputError(path.string() + ": member " + shown_text(member) + ": inflates to " + format_bytes(size) +
                       ", beyond the " + format_bytes(budget) + " that the members of an .npz of " +
                       format_bytes(archive_bytes) + " may inflate to in all (" +
                       std::to_string(kNpzInflationRatio) + " times its size, at least " +
                       format_bytes(kNpzInflationFloorBytes) + ")");
    inflated += size;
    const std::unique_ptr<ByteReader> reader = zip.open(member, size);
    const NpyHeader header = read_npy_header(*reader);
    if (!numeric(header.descr)) continue;
    take(member.substr(0, member.size() - 4), read_npy_data<T>(*reader, header));
  }
}

template void read_npz_members<float>(const std::filesystem::path&,
                                      const std::function<void(std::string, NpyArray<float>)>&);
template void read_npz_members<double>(const std::filesystem::path&,
                                       const std::function<void(std::string, NpyArray<double>)>&);

NamedArrays read_npz_arrays(const std::filesystem::path& path) {
  NamedArrays arrays;
  read_npz_members<double>(path, [&](std::string name, NpyArray<double> a) {
    arrays[std::move(name)] = Array{std::move(a.shape), std::move(a.data)};
  });
  return arrays;
}

}  // namespace kpe
