// Source files of the formats `kpe import` reads, written by the tests (and
// the import benchmark) themselves: .npy arrays in C or Fortran order, .npz
// archives through libzip, a small BVH skeleton with hand-computed joints.
#pragma once

#include <zip.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace kpe_test {

// The .npy (format 1.0) magic, version and header whose dict is `dict`,
// padded as NumPy pads it; the data follows.
inline std::string npy_header(const std::string& dict) {
  std::string header = dict;
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY\x01";
  out += '\0';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header;
}

// A little-endian .npy (format 1.0) of `values` given in C order, stored in
// C or Fortran order, as float32 ("<f4") or float64 ("<f8").
template <class T>
std::string npy_bytes(const std::vector<int64_t>& shape, const std::vector<T>& values, bool fortran = false) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 8);
  std::string dims;
  for (int64_t d : shape) dims += std::to_string(d) + ", ";
  if (shape.size() > 1) dims.resize(dims.size() - 2);
  std::string out = npy_header(std::string("{'descr': '<f") + (sizeof(T) == 4 ? "4" : "8") +
                               "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (" + dims +
                               "), }");
  // Element k in storage order: C order walks the last index fastest,
  // Fortran order the first.
  const size_t n = values.size();
  for (size_t k = 0; k < n; ++k) {
    size_t c_index = k;
    if (fortran) {
      size_t rest = k;
      c_index = 0;
      std::vector<size_t> strides(shape.size(), 1);
      for (size_t d = shape.size(); d-- > 1;) strides[d - 1] = strides[d] * shape[d];
      for (size_t d = 0; d < shape.size(); ++d) {
        c_index += (rest % shape[d]) * strides[d];
        rest /= shape[d];
      }
    }
    char bytes[sizeof(T)];
    std::memcpy(bytes, &values[c_index], sizeof(T));
    out.append(bytes, sizeof(T));
  }
  return out;
}

inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// A zip of (member name, bytes), deflated as np.savez_compressed writes it.
inline void write_npz(const std::filesystem::path& path,
                      const std::vector<std::pair<std::string, std::string>>& members) {
  std::filesystem::create_directories(path.parent_path());
  int code = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!z) throw std::runtime_error("zip_open failed for " + path.string());
  for (const auto& [name, bytes] : members) {
    zip_source_t* src = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    if (!src || zip_file_add(z, name.c_str(), src, ZIP_FL_ENC_UTF_8) < 0)
      throw std::runtime_error("zip_file_add failed for " + name);
  }
  if (zip_close(z) != 0) throw std::runtime_error("zip_close failed for " + path.string());
}

// A CMU-style (anatomical naming) skeleton in centimetres, y up, 30 fps, two
// frames: frame 0 at rest with the hips at (0, 100, 0); frame 1 turned 90
// degrees about y with the hips at (0, 100, 5). Joint world positions of
// frame 0, in KP order (kp15), are kBvhRestKp15; in frame 1 a point p of
// frame 0 is at (p.z, p.y, -p.x) about the hips, plus (0, 0, 5).
inline std::string synthetic_bvh(int frames_declared = 2) {
  return R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftHip
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftKnee
    {
      OFFSET 0 -45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftToe
      {
        OFFSET 0 -45 10
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 0 3
        }
      }
    }
  }
  JOINT RightHip
  {
    OFFSET -10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightKnee
    {
      OFFSET 0 -45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightToe
      {
        OFFSET 0 -45 10
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 0 3
        }
      }
    }
  }
  JOINT Neck
  {
    OFFSET 0 50 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Head
    {
      OFFSET 0 15 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 10 0
      }
    }
    JOINT LeftShoulder
    {
      OFFSET 18 -5 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftElbow
      {
        OFFSET 28 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftWrist
        {
          OFFSET 25 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 5 0 0
          }
        }
      }
    }
    JOINT RightShoulder
    {
      OFFSET -18 -5 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightElbow
      {
        OFFSET -28 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightWrist
        {
          OFFSET -25 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET -5 0 0
          }
        }
      }
    }
  }
}
MOTION
Frames: )" + std::to_string(frames_declared) + R"(
Frame Time: 0.0333333
0 100 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
0 100 5 0 0 90 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
)";
}

// Frame 0 of synthetic_bvh in centimetres, y up, KP order: pelvis, hips,
// knees, feet (toes), neck, shoulders, head, elbows, wrists.
inline const std::vector<std::vector<double>> kBvhRestKp15 = {
    {0, 100, 0},  {10, 100, 0}, {-10, 100, 0}, {10, 55, 0},   {-10, 55, 0},
    {10, 10, 10}, {-10, 10, 10}, {0, 150, 0},  {18, 145, 0},  {-18, 145, 0},
    {0, 165, 0},  {46, 145, 0},  {-46, 145, 0}, {71, 145, 0}, {-71, 145, 0}};

}  // namespace kpe_test
