// The restricted unpickler on hand-assembled pickles (no Python needed),
// refused globals, opcodes, truncations and cycles; MDM's results layout on
// hand-built value trees; and results.npy files that NumPy writes with
// pickle protocols 2, 3 and 4 (skipped without /usr/bin/python3 and NumPy).
#include <gtest/gtest.h>

#include <bit>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "engine/base/corpus_text.h"
#include "engine/base/error.h"
#include "engine/import/mdm_results.h"
#include "engine/io/pickle.h"
#include "tests/support/pickle_bytes.h"
#include "tests/support/temp_dir.h"

namespace {

using kpe::PickleValue;
using kpe_test::PickleBytes;
using kpe_test::write_object_npy;
using Kind = PickleValue::Kind;
namespace fs = std::filesystem;

// A [2, 3] float32 array stored big endian in Fortran order: element
// [i][j] = 10 i + j, so the stored sequence is 0, 10, 1, 11, 2, 12.
PickleBytes& fortran_big_endian_array(PickleBytes& p) {
  p.empty_array().op('(').int1(1).int1(2).int1(3).op(0x86).dtype("f4", ">").op(0x88);
  std::string data;
  for (float v : {0.0f, 10.0f, 1.0f, 11.0f, 2.0f, 12.0f}) {
    const uint32_t bits = std::bit_cast<uint32_t>(v);
    for (int i = 3; i >= 0; --i) data.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
  }
  p.bytes(data).op('t').op('b');
  return p;
}

// {'a': 1, 'b': [-7, 2.5, True, None, 'ü'], 'big': -2**40, 'arr': <array>,
//  't': ('a', 300)} in protocol 3, with memo stores and reads.
std::string hand_pickle() {
  PickleBytes p;
  p.proto(3).op('}').op('q').le(0, 1).op('(');
  p.str("a").op('q').le(1, 1).int1(1);
  p.str("b").op(']').op('(').int4(-7).real(2.5).op(0x88).op('N').str("\xc3\xbc").op('e');
  p.str("big").op(0x8a).le(6, 1).le(static_cast<uint64_t>(-(int64_t{1} << 40)), 6);
  fortran_big_endian_array(p.str("arr"));
  p.str("t").op('h').le(1, 1).op('M').le(300, 2).op(0x86);
  p.op('u').op('.');
  return p.s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const kpe::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a kpe::InputError";
  return {};
}

void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  for (const std::string& part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

TEST(Pickle, ReadsAHandAssembledDict) {
  const PickleValue v = kpe::read_pickle(hand_pickle(), "hand.pkl");
  ASSERT_EQ(v.kind, Kind::dict);
  ASSERT_EQ(v.entries.size(), 5u);
  ASSERT_NE(v.find("a"), nullptr);
  EXPECT_EQ(v.find("a")->integer, 1);
  const PickleValue& b = *v.find("b");
  ASSERT_EQ(b.kind, Kind::list);
  ASSERT_EQ(b.items.size(), 5u);
  EXPECT_EQ(b.items[0]->integer, -7);
  EXPECT_EQ(b.items[1]->kind, Kind::real);
  EXPECT_EQ(b.items[1]->real, 2.5);
  EXPECT_EQ(b.items[2]->kind, Kind::boolean);
  EXPECT_TRUE(b.items[2]->boolean);
  EXPECT_EQ(b.items[3]->kind, Kind::none);
  EXPECT_EQ(b.items[4]->text, "\xc3\xbc");
  EXPECT_EQ(v.find("big")->integer, -(int64_t{1} << 40));
  const PickleValue& arr = *v.find("arr");
  ASSERT_EQ(arr.kind, Kind::array);
  EXPECT_EQ(arr.array.shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(arr.array.kind, 'f');
  EXPECT_EQ(arr.array.to_doubles(), (std::vector<double>{0, 1, 2, 10, 11, 12}));
  const PickleValue& t = *v.find("t");
  ASSERT_EQ(t.kind, Kind::tuple);
  ASSERT_EQ(t.items.size(), 2u);
  EXPECT_EQ(t.items[0]->text, "a");  // memo entry 1
  EXPECT_EQ(t.items[1]->integer, 300);
  EXPECT_EQ(v.find("none"), nullptr);
}

// Protocol 4's opcodes: FRAME, SHORT_BINUNICODE, MEMOIZE, the 8-byte
// lengths, LONG_BINPUT / LONG_BINGET, SETITEM, APPEND, BININT2:
// {'k': ('k', b'xy', 65535, (), False), 'long': ['ab', b'c', 'ab']}.
TEST(Pickle, ReadsProtocol4Opcodes) {
  PickleBytes p;
  p.proto(4).op(0x95).le(60, 8).op('}').op(0x94);
  p.short_str("k").op(0x94).op('(').op('h').le(1, 1).op('C').le(2, 1).s += "xy";
  p.op('M').le(65535, 2).op(')').op(0x89).op('t').op('s');
  p.short_str("long").op(']');
  p.op(0x8d).le(2, 8).s += "ab";
  p.op('r').le(7, 4).op('a').op(0x8e).le(1, 8).s += "c";
  p.op('a').op('j').le(7, 4).op('a').op('s').op('.');
  const PickleValue v = kpe::read_pickle(p.s, "p4.pkl");
  ASSERT_EQ(v.kind, Kind::dict);
  const PickleValue& k = *v.find("k");
  ASSERT_EQ(k.kind, Kind::tuple);
  ASSERT_EQ(k.items.size(), 5u);
  EXPECT_EQ(k.items[0]->text, "k");
  EXPECT_EQ(k.items[1]->kind, Kind::bytes);
  EXPECT_EQ(k.items[1]->text, "xy");
  EXPECT_EQ(k.items[2]->integer, 65535);
  EXPECT_EQ(k.items[3]->kind, Kind::tuple);
  EXPECT_TRUE(k.items[3]->items.empty());
  EXPECT_EQ(k.items[4]->kind, Kind::boolean);
  EXPECT_FALSE(k.items[4]->boolean);
  const PickleValue& list = *v.find("long");
  ASSERT_EQ(list.items.size(), 3u);
  EXPECT_EQ(list.items[0]->text, "ab");
  EXPECT_EQ(list.items[1]->text, "c");
  EXPECT_EQ(list.items[2]->text, "ab");
}

TEST(Pickle, RefusesEveryTruncation) {
  const std::string full = hand_pickle();
  for (size_t n = 0; n < full.size(); ++n)
    expect_mentions(error_of([&] { kpe::read_pickle(std::string_view(full).substr(0, n), "cut.pkl"); }),
                    {"cut.pkl", "truncated"});
}

TEST(Pickle, RefusesOsSystem) {
  PickleBytes p;
  p.proto(2).global("os", "system").str("echo hello").op(0x85).op('R').op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(p.s, "evil.npy", 128); }),
                  {"evil.npy", "os.system", "byte 130", "not allowed"});
}

TEST(Pickle, RefusesBuiltinsEvalThroughStackGlobal) {
  PickleBytes p;
  p.proto(4).op(0x95).le(30, 8).short_str("builtins").op(0x94).short_str("eval").op(0x94);
  const size_t at = p.s.size();
  p.op(0x93).short_str("1 + 1").op(0x85).op('R').op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(p.s, "evil.npy"); }),
                  {"evil.npy", "builtins.eval", "byte " + std::to_string(at)});
}

TEST(Pickle, RefusesOtherOpcodesCallsAndCycles) {
  // INT (text protocol 0)
  expect_mentions(error_of([] { kpe::read_pickle("\x80\x02I1\n.", "op.pkl"); }), {"op.pkl", "opcode 0x49", "byte 2"});
  // numpy.ndarray called directly rather than through _reconstruct
  PickleBytes direct;
  direct.proto(2).global("numpy", "ndarray").int1(3).op(0x85).op('R').op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(direct.s, "call.pkl"); }), {"call.pkl", "numpy.ndarray"});
  // a list that contains itself
  PickleBytes cycle;
  cycle.proto(2).op(']').op('q').le(0, 1).op('h').le(0, 1).op('a').op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(cycle.s, "cycle.pkl"); }), {"cycle.pkl", "itself"});
  // a string dtype
  PickleBytes text_dtype;
  text_dtype.proto(2).dtype("U8", "<").op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(text_dtype.s, "u.pkl"); }), {"u.pkl", "'U8'"});
}

constexpr int64_t kMiB = int64_t{1} << 20;

// Every array path (C and Fortran order, each numeric dtype, objects)
// counts the data a state holds against the declared shape before anything
// is sized from the shape: here 2^40 elements and 12 bytes (the Fortran
// reorder's positions alone were 8 TB).
TEST(Pickle, RefusesAHugeDeclaredShapeBeforeAllocating) {
  const std::vector<int64_t> shape{int64_t{1} << 20, int64_t{1} << 20};
  for (bool fortran : {false, true}) {
    for (const char* code : {"f4", "f8", "i1", "i2", "i4", "i8", "u1", "u2", "u4", "u8", "b1"}) {
      SCOPED_TRACE(std::string(code) + (fortran ? " Fortran" : " C"));
      PickleBytes p;
      p.proto(2).array(shape, code, std::string(12, '\0'), fortran, code[0] == 'b' || code[1] == '1' ? "|" : "<");
      expect_mentions(error_of([&] { kpe::read_pickle(p.op('.').s, "huge.pkl"); }),
                      {"huge.pkl", "holds 12 data bytes for 1099511627776 elements"});
    }
    PickleBytes objects;
    objects.proto(2).empty_array().array_state(shape, "O8", "|", fortran).op(']').op('(').op('N').op('N').op('e');
    expect_mentions(error_of([&] { kpe::read_pickle(objects.end_array().op('.').s, "huge.pkl"); }),
                    {"huge.pkl", "object array of 1099511627776 elements"});
  }
}

// Shape products are checked as they are formed: (2^32, 2^32) wrapped to
// 0 elements, and an array of that shape with no data was accepted.
TEST(Pickle, RefusesAShapeWhoseElementCountOverflows) {
  for (const std::vector<int64_t>& shape : {std::vector<int64_t>{int64_t{1} << 32, int64_t{1} << 32},
                                            std::vector<int64_t>{1 << 24, 22, 3, int64_t{1} << 40}}) {
    PickleBytes p;
    p.proto(2).array(shape, "f4", "").op('.');
    expect_mentions(error_of([&] { kpe::read_pickle(p.s, "wrap.pkl"); }), {"wrap.pkl", "more than 2^40 elements"});
  }
  // A shape is small whatever the pickle: at most NumPy's 64 dimensions.
  PickleBytes ranks;
  ranks.proto(2).array(std::vector<int64_t>(65, 1), "f4", std::string(4, '\0')).op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(ranks.s, "rank.pkl"); }), {"rank.pkl", "65 dimensions"});
}

// 4 MB of NONE opcodes: each made an object of a few hundred bytes. What
// the machine holds is bounded by the pickle's size; so is each MARK's.
TEST(Pickle, RefusesAPickleThatWouldHoldFarMoreThanItsSize) {
  for (const char op : {'N', '('}) {
    const std::string ops = "\x80\x02" + std::string(4 * kMiB, op) + ".";
    expect_mentions(error_of([&] { kpe::read_pickle(ops, "ops.pkl"); }),
                    {"ops.pkl", "pickle at byte", "would hold more than 24.0 MiB (25165830 bytes) in memory",
                     "for a pickle of 4.0 MiB (4194307 bytes)"});
  }
}

// One 100 KB data string stored once in the memo and given to 1,000
// arrays: each array held its own copy (100 MB from a 200 KB pickle).
TEST(Pickle, RefusesOneMemoisedDataStringRebuiltIntoManyArrays) {
  PickleBytes p;
  p.proto(2).op(']').op('(');
  p.empty_array().array_state({25'000}, "f4", "<", false).bytes(std::string(100'000, '\0')).put(1).end_array();
  for (int i = 1; i < 1000; ++i) p.empty_array().array_state({25'000}, "f4", "<", false).get(1).end_array();
  p.op('e').op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(p.s, "arrays.pkl"); }), {"arrays.pkl", "would hold more than"});
}

// A value the memo shares is held once, but a reader that copies each
// reference (MDM's captions into samples) would hold it as often as it is
// referenced: one 100 KB string in 1,000 entries, and a list of ten
// references to a list of ten references ... (ten levels: 10^10 strings).
TEST(Pickle, RefusesSharedValuesThatExpandFarBeyondItsSize) {
  PickleBytes flat;
  flat.proto(2).op(']').op('(').str(std::string(100'000, 'a')).put(1);
  for (int i = 1; i < 1000; ++i) flat.get(1);
  flat.op('e').op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(flat.s, "flat.pkl"); }), {"flat.pkl", "expands to more than"});
  PickleBytes nested;
  nested.proto(2);
  const std::function<void(uint32_t)> level = [&](uint32_t k) {  // level k-1 built, stored, referenced 9 times more
    if (k == 0) return void(nested.str("laugh"));
    nested.op(']').op('(');
    level(k - 1);
    nested.put(k - 1);
    for (int i = 0; i < 9; ++i) nested.get(k - 1);
    nested.op('e');
  };
  level(10);
  nested.op('.');
  expect_mentions(error_of([&] { kpe::read_pickle(nested.s, "laughs.pkl"); }),
                  {"laughs.pkl", "expands to more than"});
  // MDM's own sharing, a prompt referenced once per repetition, is far
  // below the bound.
  PickleBytes reps;
  reps.proto(2).op(']').op('(').str("a person walks forward").put(1).get(1).get(1).op('e').op('.');
  EXPECT_EQ(kpe::read_pickle(reps.s, "reps.pkl").items.size(), 3u);
}

TEST(Pickle, ReadsAnObjectNpyAndNamesItInErrors) {
  kpe_test::TempDir dir;
  write_object_npy(dir.file("hand.npy"), hand_pickle());
  EXPECT_EQ(kpe::read_npy_pickle(dir.file("hand.npy")).find("a")->integer, 1);
  PickleBytes evil;
  evil.proto(2).global("subprocess", "Popen").op('.');
  write_object_npy(dir.file("evil.npy"), evil.s);
  expect_mentions(error_of([&] { kpe::read_npy_pickle(dir.file("evil.npy")); }),
                  {dir.file("evil.npy"), "subprocess.Popen", "byte 130"});  // after the 128-byte header
  expect_mentions(error_of([&] { kpe::read_npy_pickle(dir.file("missing.npy")); }), {"missing.npy", "no such file"});
}

// MDM's results as a value tree: motion[n, j, c, f] = 10000 n + 100 j + 10 c + f.
struct MdmTree {
  int samples = 2, repetitions = 3, frames = 7;
  std::vector<int64_t> lengths{7, 5, 2, 6, 3, 4};
  int64_t stated_samples = 0;     // num_samples written, if not `samples`
  std::vector<std::string> skip;  // keys left out
  std::vector<std::string> texts;  // the prompts, if not "prompt K"

  static std::shared_ptr<PickleValue> node(Kind kind) {
    auto v = std::make_shared<PickleValue>();
    v->kind = kind;
    return v;
  }
  PickleValue build() const {
    const int n = samples * repetitions;
    auto motion = node(Kind::array);
    motion->array.shape = {n, 22, 3, frames};
    motion->array.kind = 'f';
    motion->array.itemsize = 4;
    for (int s = 0; s < n; ++s)
      for (int j = 0; j < 22; ++j)
        for (int c = 0; c < 3; ++c)
          for (int f = 0; f < frames; ++f) {
            const float v = static_cast<float>(10000 * s + 100 * j + 10 * c + f);
            const auto* b = reinterpret_cast<const uint8_t*>(&v);
            motion->array.bytes.insert(motion->array.bytes.end(), b, b + 4);
          }
    auto lens = node(Kind::array);
    lens->array.shape = {static_cast<int64_t>(lengths.size())};
    lens->array.kind = 'i';
    lens->array.itemsize = 8;
    for (int64_t l : lengths) {
      const auto* b = reinterpret_cast<const uint8_t*>(&l);
      lens->array.bytes.insert(lens->array.bytes.end(), b, b + 8);
    }
    auto text = node(Kind::list);
    for (int s = 0; s < n; ++s) {
      auto t = node(Kind::string);
      t->text = texts.empty() ? "prompt " + std::to_string(s % samples) : texts[s];
      text->items.push_back(t);
    }
    auto integer = [](int64_t i) {
      auto v = node(Kind::integer);
      v->integer = i;
      return v;
    };
    PickleValue dict;
    dict.kind = Kind::dict;
    auto put = [&](const std::string& key, std::shared_ptr<const PickleValue> value) {
      if (std::find(skip.begin(), skip.end(), key) != skip.end()) return;
      auto k = node(Kind::string);
      k->text = key;
      dict.entries.emplace_back(k, std::move(value));
    };
    put("motion", motion);
    put("text", text);
    put("lengths", lens);
    put("num_samples", integer(stated_samples ? stated_samples : samples));
    put("num_repetitions", integer(repetitions));
    return dict;
  }
};

void expect_mdm_samples(const std::vector<kpe::MdmSample>& out, const MdmTree& tree) {
  ASSERT_EQ(out.size(), tree.lengths.size());
  for (size_t s = 0; s < out.size(); ++s) {
    const int r = static_cast<int>(s) / tree.samples, i = static_cast<int>(s) % tree.samples;
    EXPECT_EQ(out[s].name, "rep" + std::to_string(r) + "/0000" + std::to_string(i));
    EXPECT_EQ(out[s].frames, tree.lengths[s]);
    ASSERT_EQ(out[s].joints.size(), static_cast<size_t>(tree.lengths[s] * 22 * 3));
    for (int64_t f = 0; f < out[s].frames; ++f)
      for (int j = 0; j < 22; ++j)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(out[s].joints[(f * 22 + j) * 3 + c], static_cast<float>(10000 * s + 100 * j + 10 * c + f))
              << s << " " << f << " " << j << " " << c;
  }
}

TEST(MdmResults, SamplesFromTheLayout) {
  const MdmTree tree;
  const std::vector<kpe::MdmSample> out = kpe::mdm_samples(tree.build(), "results.npy");
  expect_mdm_samples(out, tree);
  EXPECT_EQ(out[3].text, "prompt 1");
  EXPECT_EQ(kpe::kMdmFormat.fps, 20.0);
  EXPECT_EQ(kpe::kMdmFormat.up, kpe::UpAxis::y);
}

TEST(MdmResults, RefusesBadLayouts) {
  for (const char* key : {"motion", "text", "lengths", "num_samples", "num_repetitions"}) {
    MdmTree tree;
    tree.skip = {key};
    expect_mentions(error_of([&] { kpe::mdm_samples(tree.build(), "results.npy"); }),
                    {"results.npy", std::string("'") + key + "'"});
  }
  MdmTree long_one;
  long_one.lengths[4] = 8;
  expect_mentions(error_of([&] { kpe::mdm_samples(long_one.build(), "results.npy"); }),
                  {"results.npy", "rep2/00000", "length 8"});
  MdmTree short_one;
  short_one.lengths[1] = 1;
  expect_mentions(error_of([&] { kpe::mdm_samples(short_one.build(), "results.npy"); }),
                  {"results.npy", "rep0/00001", "length 1"});
  MdmTree miscounted;
  miscounted.stated_samples = 3;  // 3 x 3 != 6 motions
  expect_mentions(error_of([&] { kpe::mdm_samples(miscounted.build(), "results.npy"); }),
                  {"results.npy", "6 motions", "num_samples 3"});
  PickleValue list;
  list.kind = Kind::list;
  expect_mentions(error_of([&] { kpe::mdm_samples(list, "results.npy"); }), {"results.npy", "not a dict"});
}

// A prompt is stored as the sample's caption: one that is not UTF-8, holds
// a NUL byte or passes kMaxCaptionBytes is refused, naming the sample.
TEST(MdmResults, RefusesCaptionsACorpusCannotHold) {
  const std::pair<std::string, std::string> cases[] = {
      {"caf\xe9", "'text' of rep1/00001 is not valid UTF-8"},
      {std::string("walks\0runs", 10), "'text' of rep1/00001 holds a NUL byte (at byte 5)"},
      {std::string(kpe::kMaxCaptionBytes + 1, 'a'), "'text' of rep1/00001 is 16385 bytes, over the 16384"}};
  for (const auto& [text, problem] : cases) {
    MdmTree tree;
    tree.texts = {"a", "b", "c", text, "e", "f"};
    expect_mentions(error_of([&] { kpe::mdm_samples(tree.build(), "results.npy"); }), {"results.npy", problem});
  }
  MdmTree at_limit;
  at_limit.texts = {"a", "b", "c", std::string(kpe::kMaxCaptionBytes, 'a'), "e", "f"};
  EXPECT_EQ(kpe::mdm_samples(at_limit.build(), "results.npy")[3].text.size(), kpe::kMaxCaptionBytes);
}

// MDM's sample script: np.save of the results dict (protocol 3), or the same
// .npy header followed by pickle.dump at protocol argv[2].
const char* kWriteResultsScript = R"(
import sys, pickle, numpy as np
path, protocol = sys.argv[1], int(sys.argv[2])
S, R, T = 2, 3, 7
n, j, c, f = np.meshgrid(np.arange(S * R), np.arange(22), np.arange(3), np.arange(T), indexing='ij')
results = {
    'motion': (10000 * n + 100 * j + 10 * c + f).astype(np.float32),
    'text': ['prompt %d' % (k % S) if k != 5 else 'ein Mensch l\u00e4uft' for k in range(S * R)],
    'lengths': np.array([7, 5, 2, 6, 3, 4]),
    'num_samples': np.int64(S),
    'num_repetitions': R,
    'fortran_f8': np.asfortranarray(np.arange(6, dtype='>f8').reshape(2, 3)),
}
if protocol == 3:
    np.save(path, results)
else:
    with open(path, 'wb') as fp:
        np.lib.format.write_array_header_1_0(fp, {'descr': '|O', 'fortran_order': False, 'shape': ()})
        pickle.dump(np.array(results, dtype=object), fp, protocol=protocol)
)";

TEST(MdmResults, ReadsWhatNumPyWrites) {
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with NumPy";
  kpe_test::TempDir dir;
  const std::string script = dir.file("write.py");
  std::ofstream(script) << kWriteResultsScript;
  for (int protocol : {2, 3, 4}) {
    SCOPED_TRACE("protocol " + std::to_string(protocol));
    const std::string path = dir.file("results" + std::to_string(protocol) + ".npy");
    const std::string command = "/usr/bin/python3 " + script + " " + path + " " + std::to_string(protocol);
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const std::vector<kpe::MdmSample> out = kpe::read_mdm_results(path);
    expect_mdm_samples(out, MdmTree{});
    EXPECT_EQ(out[4].text, "prompt 0");
    EXPECT_EQ(out[5].text, "ein Mensch l\xc3\xa4uft");
    const PickleValue results = kpe::read_npy_pickle(path);
    const PickleValue* fortran = results.find("fortran_f8");
    ASSERT_NE(fortran, nullptr);
    EXPECT_EQ(fortran->array.shape, (std::vector<int64_t>{2, 3}));
    EXPECT_EQ(fortran->array.to_doubles(), (std::vector<double>{0, 1, 2, 3, 4, 5}));
  }
}

}  // namespace
