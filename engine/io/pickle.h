// A restricted reader of Python pickles, for the data files other tools write
// with np.save of Python objects (e.g. MDM's results.npy). kpe never executes
// a pickle: it interprets the opcodes that pickled containers, numbers,
// strings and NumPy arrays use (protocols 2 to 4), and of the globals only
// those that rebuild a NumPy array, dtype or scalar, plus the two protocol 2
// spells bytes with (_codecs.encode, bytes). Anything else is refused with an
// InputError naming the file, the opcode or global and its byte offset.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kpe {

struct PickleValue;

// A NumPy array rebuilt from its pickled state, in C order and native (little
// endian) byte order whatever the pickle stored.
struct PickledArray {
  std::vector<int64_t> shape;
  char kind = 'f';   // NumPy's dtype kind: 'f' float, 'i' signed, 'u' unsigned, 'b' bool, 'O' object
  int itemsize = 4;  // bytes per element (of numbers; 8 for objects)
  std::vector<uint8_t> bytes;                        // numbers: product(shape) * itemsize
  std::vector<std::shared_ptr<const PickleValue>> objects;  // kind 'O': product(shape) values

  int64_t size() const;  // product of the shape (at most kMaxPickledArrayElements)
  // The elements converted, for a numeric or bool array; throws kpe::Error
  // for an object array.
  std::vector<double> to_doubles() const;
  std::vector<int64_t> to_integers() const;  // throws for a float array too
};

struct PickleValue {
  enum class Kind { none, boolean, integer, real, string, bytes, list, tuple, dict, array };
  Kind kind = Kind::none;
  bool boolean = false;
  int64_t integer = 0;
  double real = 0.0;
  std::string text;  // string (UTF-8) or bytes
  std::vector<std::shared_ptr<const PickleValue>> items;  // list, tuple
  std::vector<std::pair<std::shared_ptr<const PickleValue>, std::shared_ptr<const PickleValue>>>
      entries;  // dict, in insertion order
  PickledArray array;

  // The value of the dict entry whose key is the string `key`; nullptr if
  // none (or if this is not a dict).
  const PickleValue* find(std::string_view key) const;
};

// "dict", "list", "int", ... for messages.
const char* kind_name(PickleValue::Kind kind);

// What one pickle may cost beyond its own bytes: the objects, stack, memo
// and arrays the reader makes of it take at most pickle_memory_bound(its
// size), and so do its values expanded, a value the memo shares counted
// once per reference (as a reader that copies each reference, e.g. MDM's
// prompts into samples, would hold it). NumPy's pickles of arrays hold
// about their own size; a crafted one (megabytes of one-byte opcodes that
// each make an object, one memoised string given to a thousand arrays or
// samples) is refused with an InputError saying so.
inline constexpr uint64_t kPickleBaseBytes = uint64_t{16} << 20;
inline constexpr uint64_t kPickleBytesPerByte = 2;
constexpr uint64_t pickle_memory_bound(uint64_t pickle_bytes) {
  return kPickleBaseBytes + kPickleBytesPerByte * pickle_bytes;
}
// An array has at most 2^40 elements, its shape's products checked as they
// are formed, and holds exactly the data its shape and dtype need: both are
// checked before anything is sized from the shape.
inline constexpr uint64_t kMaxPickledArrayElements = uint64_t{1} << 40;

// Interprets one pickle. `source` names the file in messages and
// `base_offset` is where the pickle starts in it (offsets in messages are
// file offsets). Throws kpe::InputError for a refused opcode or global, a
// truncated or malformed pickle, an unsupported dtype, an array whose data
// is not what its shape declares, a pickle past pickle_memory_bound.
PickleValue read_pickle(std::string_view bytes, const std::string& source, uint64_t base_offset = 0);

// A .npy file of dtype object ('|O'): the pickled array it holds. A 0-d
// object array, as np.save writes for a dict, is unwrapped to its one
// element. Throws kpe::InputError for a missing file, a file that is not
// .npy, or a .npy of another dtype.
PickleValue read_npy_pickle(const std::string& path);

}  // namespace kpe
