#include "host/kpg/describe_run.h"

#include <memory>
#include <nlohmann/json.hpp>

#include "engine/base/error.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/kp_file.h"

namespace kpe {
namespace {

// Sequences to describe: the one named, or all.
std::vector<int64_t> selected(const std::string& path, const std::vector<std::string>& names, const std::string& name) {
  std::vector<int64_t> out;
  for (int64_t n = 0; n < static_cast<int64_t>(names.size()); ++n)
    if (name.empty() || names[n] == name) out.push_back(n);
  if (out.empty()) throw InputError(path + ": no sequence '" + name + "'");
  if (!name.empty()) out.resize(1);
  return out;
}

DescribeResult describe_kp_file(const DescribeRequest& r) {
  const KpReader reader = KpReader::open(r.input);
  DescribeResult result;
  result.profile = profile_from_id(reader.header().profile);
  result.available = reader.header().available;
  const Catalog& catalog = Catalog::get(result.profile);
  for (int64_t n : selected(r.input, reader.names(), r.name)) {
    const int64_t first = reader.offsets()[n], count = reader.offsets()[n + 1] - first;
    DescribedMotion m{reader.names()[n], reader.read_kp(first, count), {}};
    const std::vector<float> indicators =
        reader.header().with_indicators ? reader.read_indicators(first, count) : std::vector<float>{};
    m.description = describe_motion(m.sequence(), catalog, result.available,
                                     indicators.empty() ? nullptr : indicators.data(), r.min_run, reader.fps());
    result.motions.push_back(std::move(m));
  }
  return result;
}

DescribeResult describe_corpus(const DescribeRequest& r) {
  const CorpusReader reader = CorpusReader::open(r.input);
  DescribeResult result;
  result.profile = r.profile;
  const Catalog& catalog = Catalog::get(r.profile);
  result.available = phrase_availability(reader.skeleton(), catalog);
  ThreadPool pool(r.threads);
  const std::unique_ptr<Extractor> extractor = make_extractor(
      r.device, {r.profile, r.threshold.value_or(default_threshold(r.profile)), result.available}, pool);
  for (int64_t n : selected(r.input, reader.names(), r.name)) {
    const MotionBatch batch = reader.read(n, 1, pool);
    DescribedMotion m{reader.names()[n], std::vector<int8_t>(batch.frames() * kNumPhrases), {}};
    std::vector<float> indicators(m.kp.size());
    extractor->extract(view_of(batch), {m.kp.data(), indicators.data()});
    m.description = describe_motion(m.sequence(), catalog, result.available, indicators.data(), r.min_run, kKpFps);
    result.motions.push_back(std::move(m));
  }
  return result;
}

std::vector<double> seconds_of(const FrameRange& r, double fps) {
  return {static_cast<double>(r.first) / fps, static_cast<double>(r.last + 1) / fps};
}

}  // namespace

DescribeResult run_describe(const DescribeRequest& request) {
  if (request.min_run < 1) throw Error("--min-run " + std::to_string(request.min_run) + ": must be at least 1");
  const std::string kind = describe_h5(request.input).value("kind", "");
  if (kind == "kp") return describe_kp_file(request);
  if (kind == "corpus") return describe_corpus(request);
  throw InputError(request.input + ": neither a KP file nor a motion corpus");
}

std::string describe_json(const DescribeResult& result) {
  const Catalog& catalog = Catalog::get(result.profile);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const DescribedMotion& m : result.motions) {
    const MotionDescription& d = m.description;
    nlohmann::ordered_json j;
    j["name"] = m.name;
    j["frames"] = d.frames;
    j["fps"] = d.fps;
    j["runs"] = nlohmann::ordered_json::array();
    for (const PhraseRun& r : d.runs)
      j["runs"].push_back({{"phrase", catalog[r.column].id()}, {"column", r.column}, {"sign", r.sign},
                           {"text", catalog[r.column].text(r.sign)}, {"frames", {r.frames.first, r.frames.last}},
                           {"seconds", seconds_of(r.frames, d.fps)}, {"magnitude", r.magnitude}});
    j["sentences"] = nlohmann::ordered_json::array();
    for (const DescriptionSpan& s : d.spans) {
      std::vector<std::string> phrases;
      for (const DescribedPhrase& p : s.phrases) phrases.push_back(p.text);
      j["sentences"].push_back({{"frames", {s.frames.first, s.frames.last}}, {"seconds", seconds_of(s.frames, d.fps)},
                                {"phrases", phrases}});
    }
    out.push_back(std::move(j));
  }
  return out.dump(2) + "\n";
}

}  // namespace kpe
