#include "engine/import/mdm_results.h"

#include <cstdio>

#include "engine/base/corpus_text.h"
#include "engine/base/error.h"

namespace kpe {
namespace {

struct Source {
  const PickleValue& results;
  const std::string& name;

  [[noreturn]] void fail(const std::string& problem) const { throw InputError(name + ": MDM results " + problem); }

  const PickleValue& key(const char* k) const {
    const PickleValue* v = results.find(k);
    if (!v) fail("have no '" + std::string(k) + "'");
    return *v;
  }
  // A Python int or a 0-d / one-element NumPy integer.
  int64_t integer(const char* k) const {
    const PickleValue& v = key(k);
    if (v.kind == PickleValue::Kind::integer) return v.integer;
    if (v.kind == PickleValue::Kind::array && v.array.size() == 1 && v.array.kind != 'f' && v.array.kind != 'O')
      return v.array.to_integers()[0];
    fail("'" + std::string(k) + "' is a " + kind_name(v.kind) + ", not an integer");
  }
  const PickledArray& array(const char* k, char kind_a, char kind_b) const {
    const PickleValue& v = key(k);
    if (v.kind != PickleValue::Kind::array || (v.array.kind != kind_a && v.array.kind != kind_b))
      fail("'" + std::string(k) + "' is not a numeric array of the right kind");
    return v.array;
  }
};

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

}  // namespace

std::vector<MdmSample> mdm_samples(const PickleValue& results, const std::string& source) {
  const Source src{results, source};
  if (results.kind != PickleValue::Kind::dict)
    src.fail("are a " + std::string(kind_name(results.kind)) + ", not a dict");
  const PickledArray& motion = src.array("motion", 'f', 'f');
  const PickledArray& lengths_array = src.array("lengths", 'i', 'u');
  const PickleValue& texts = src.key("text");
  const int64_t samples = src.integer("num_samples"), repetitions = src.integer("num_repetitions");

  if (motion.shape.size() != 4 || motion.shape[1] != kHumanml3dJoints || motion.shape[2] != 3)
    src.fail("'motion' has shape " + shape_text(motion.shape) + ", not [N, 22, 3, T]");
  const int64_t n = motion.shape[0], t_max = motion.shape[3];
  // By division: num_samples x num_repetitions may wrap.
  if (samples < 1 || repetitions < 1 || n % samples != 0 || n / samples != repetitions)
    src.fail("hold " + std::to_string(n) + " motions, not num_repetitions " + std::to_string(repetitions) +
             " x num_samples " + std::to_string(samples));
  if (lengths_array.shape != std::vector<int64_t>{n})
    src.fail("'lengths' has shape " + shape_text(lengths_array.shape) + ", not [" + std::to_string(n) + "]");
  if ((texts.kind != PickleValue::Kind::list && texts.kind != PickleValue::Kind::tuple) ||
      static_cast<int64_t>(texts.items.size()) != n)
    src.fail("'text' is not a list of " + std::to_string(n) + " strings");

  const std::vector<double> xyz = motion.to_doubles();  // [N, 22, 3, T]
  const std::vector<int64_t> lengths = lengths_array.to_integers();
  std::vector<MdmSample> out(static_cast<size_t>(n));
  for (int64_t s = 0; s < n; ++s) {
    MdmSample& sample = out[s];
    char name[48];
    std::snprintf(name, sizeof name, "rep%lld/%05lld", static_cast<long long>(s / samples),
                  static_cast<long long>(s % samples));
    sample.name = name;
    const PickleValue& text = *texts.items[s];
    if (text.kind != PickleValue::Kind::string) src.fail("'text' of " + sample.name + " is not a string");
    if (const std::string problem = caption_problem(text.text); !problem.empty())
      src.fail("'text' of " + sample.name + " " + problem);
    sample.text = text.text;
    sample.frames = lengths[s];
    if (sample.frames < 2 || sample.frames > t_max)
      src.fail("length " + std::to_string(sample.frames) + " of " + sample.name + " is outside 2.." +
               std::to_string(t_max));
    sample.joints.resize(static_cast<size_t>(sample.frames) * kHumanml3dJoints * 3);
    for (int64_t f = 0; f < sample.frames; ++f)
      for (int j = 0; j < kHumanml3dJoints; ++j)
        for (int c = 0; c < 3; ++c)
          sample.joints[(f * kHumanml3dJoints + j) * 3 + c] =
              static_cast<float>(xyz[((s * kHumanml3dJoints + j) * 3 + c) * t_max + f]);
  }
  return out;
}

std::vector<MdmSample> read_mdm_results(const std::string& path) { return mdm_samples(read_npy_pickle(path), path); }

}  // namespace kpe
