#include "engine/import/body_model_file.h"

#include <array>
#include <cstddef>
#include <filesystem>

#include "engine/base/error.h"
#include "engine/io/byte_reader.h"
#include "engine/import/npz_arrays.h"

namespace kpe {
namespace {

// A Python pickle of protocol 2 or later starts with the PROTO opcode 0x80;
// a .pkl that is a zip after all (renamed .npz) is read as one.
bool is_pickle(const std::string& path) {
  FileByteReader in(path);
  std::array<std::byte, 2> head{};
  const size_t n = in.read(head);
  const bool zip = n == 2 && head[0] == std::byte{'P'} && head[1] == std::byte{'K'};
  if (zip) return false;
  return (n > 0 && head[0] == std::byte{0x80}) || std::filesystem::path(path).extension() == ".pkl";
}

}  // namespace

BodyModel read_body_model_file(const std::string& path) {
  if (is_pickle(path))
    throw InputError(path +
                     ": a .pkl body model; kpe reads the .npz form (SMPLX_NEUTRAL.npz etc. from the SMPL-X "
                     "download, or np.savez of the pickle's arrays, converted with np.array)");
  return BodyModel(read_npz_arrays(path), path);
}

}  // namespace kpe
