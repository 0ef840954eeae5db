// Pickles assembled opcode by opcode (no Python needed), for the restricted
// unpickler's tests and for crafted MDM results files: NumPy arrays with any
// declared shape and data, memo stores and references, and the .npy header
// of dtype object that MDM's results.npy has.
#pragma once

#include <bit>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "engine/io/npy_writer.h"

namespace kpe_test {

struct PickleBytes {
  std::string s;
  PickleBytes& op(unsigned char c) { return s.push_back(static_cast<char>(c)), *this; }
  PickleBytes& le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    return *this;
  }
  PickleBytes& proto(int p) { return op(0x80).op(static_cast<unsigned char>(p)); }
  PickleBytes& str(const std::string& v) { return op('X').le(v.size(), 4), s += v, *this; }
  PickleBytes& short_str(const std::string& v) { return op(0x8c).le(v.size(), 1), s += v, *this; }
  PickleBytes& bytes(const std::string& v) { return op('B').le(v.size(), 4), s += v, *this; }
  PickleBytes& int1(int v) { return op('K').le(v, 1); }
  PickleBytes& int4(int32_t v) { return op('J').le(static_cast<uint32_t>(v), 4); }
  PickleBytes& int8(int64_t v) { return op(0x8a).le(8, 1).le(static_cast<uint64_t>(v), 8); }  // LONG1
  PickleBytes& put(uint32_t index) { return op('r').le(index, 4); }  // LONG_BINPUT
  PickleBytes& get(uint32_t index) { return op('j').le(index, 4); }  // LONG_BINGET
  PickleBytes& real(double v) {
    op('G');
    const uint64_t bits = std::bit_cast<uint64_t>(v);
    for (int i = 7; i >= 0; --i) s.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
    return *this;
  }
  PickleBytes& global(const std::string& module, const std::string& name) {
    return op('c'), s += module + "\n" + name + "\n", *this;
  }
  // numpy.dtype(code, False, True) with its state: byte order `order`.
  PickleBytes& dtype(const std::string& code, const std::string& order) {
    global("numpy", "dtype").str(code).op(0x89).op(0x88).op(0x87).op('R');
    op('(').int1(3).str(order).op('N').op('N').op('N').int4(-1).int4(-1).int1(0).op('t');
    return op('b');
  }
  // _reconstruct(numpy.ndarray, (0,), b'b') without its state.
  PickleBytes& empty_array() {
    global("numpy.core.multiarray", "_reconstruct").global("numpy", "ndarray").int1(0).op(0x85);
    op('C').le(1, 1).s += "b";
    return op(0x87).op('R');
  }
  // The array's BUILD state (1, shape, dtype, fortran, DATA) up to DATA,
  // which the caller pushes (bytes, a memo reference, a list of objects)
  // before end_array().
  PickleBytes& array_state(const std::vector<int64_t>& shape, const std::string& code, const std::string& order,
                           bool fortran) {
    op('(').int1(1).op('(');
    for (int64_t d : shape) int8(d);
    op('t').dtype(code, order).op(fortran ? 0x88 : 0x89);
    return *this;
  }
  PickleBytes& end_array() { return op('t').op('b'); }
  // A whole numeric array of `shape` holding `data` (whatever its length).
  PickleBytes& array(const std::vector<int64_t>& shape, const std::string& code, const std::string& data,
                     bool fortran = false, const std::string& order = "<") {
    return empty_array().array_state(shape, code, order, fortran).bytes(data).end_array();
  }
};

// MDM's results dict, assembled: `motion` float32 [N, 22, 3, T] (all zeros,
// a still pose, unless `motion_data` or `motion_shape` say otherwise),
// `text` one caption per sample, `lengths` T each, `num_samples` N,
// `num_repetitions` 1. With `shared_caption`, the caption is stored once in
// the memo and every sample's entry is a reference to it.
struct MdmPickle {
  int64_t samples = 2, frames = 2;
  std::vector<int64_t> motion_shape;  // empty: {samples, 22, 3, frames}
  bool fortran = false;
  bool explicit_motion_data = false;
  std::string motion_data;                // with explicit_motion_data
  std::vector<std::string> captions;      // empty: "caption K"
  std::string shared_caption;             // non-empty: every sample's caption, memoised

  std::string pickle() const {
    PickleBytes p;
    p.proto(3).op('}').op('(');
    const std::vector<int64_t> shape =
        motion_shape.empty() ? std::vector<int64_t>{samples, 22, 3, frames} : motion_shape;
    p.str("motion").array(shape, "f4",
                          explicit_motion_data ? motion_data
                                               : std::string(static_cast<size_t>(samples * 22 * 3 * frames) * 4, '\0'),
                          fortran);
    p.str("text").op(']');
    for (int64_t k = 0; k < samples; k += 1000) {  // APPENDS in batches, as pickle writes them
      p.op('(');
      for (int64_t s = k; s < samples && s < k + 1000; ++s) {
        if (shared_caption.empty())
          p.str(captions.empty() ? "caption " + std::to_string(s) : captions[s]);
        else if (s == 0)
          p.str(shared_caption).put(7);
        else
          p.get(7);
      }
      p.op('e');
    }
    std::string lengths;
    for (int64_t s = 0; s < samples; ++s)
      for (int i = 0; i < 8; ++i) lengths.push_back(static_cast<char>((static_cast<uint64_t>(frames) >> (8 * i)) & 0xff));
    p.str("lengths").array({samples}, "i8", lengths);
    p.str("num_samples").int8(samples).str("num_repetitions").int1(1);
    return p.op('u').op('.').s;
  }
};

// A .npy 1.0 file of dtype object holding `pickle`, as np.save writes one.
inline std::string object_npy(const std::string& pickle) {
  return kpe::npy_header_bytes("|O", {}) + pickle;
}

inline void write_object_npy(const std::string& path, const std::string& pickle) {
  std::ofstream(path, std::ios::binary) << object_npy(pickle);
}

}  // namespace kpe_test
