#include "host/find/run_index.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "engine/base/error.h"
#include "host/hdf5/atomic_output.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

constexpr char kMagic[8] = {'K', 'P', 'E', 'R', 'U', 'N', 'I', 'X'};
constexpr uint32_t kVersion = 1;

struct InputIdentity {
  uint64_t size = 0;
  int64_t mtime_ns = 0;
  uint64_t inode = 0, device = 0;
  bool operator==(const InputIdentity&) const = default;
};

std::optional<InputIdentity> identity_of(const std::string& path) {
  struct stat s {};
  if (::stat(path.c_str(), &s) != 0) return std::nullopt;
  return InputIdentity{static_cast<uint64_t>(s.st_size), int64_t{s.st_mtim.tv_sec} * 1000000000 + s.st_mtim.tv_nsec,
                       static_cast<uint64_t>(s.st_ino), static_cast<uint64_t>(s.st_dev)};
}

struct RunIndexHeader {
  char magic[8];
  uint32_t version = kVersion;
  uint32_t min_run = kIndexMinRun;
  InputIdentity input;
  uint32_t profile = 0;
  uint32_t with_indicators = 0;
  double threshold = 0.0;
  double defaults[kNumPhraseTypes] = {};  // default_min_amplitude_per_height()
  uint64_t sequences = 0, lists = 0, flushes = 0, records = 0;
  uint64_t footer_hash = 0;
};

RunIndexHeader header_for(const InputIdentity& input, const RunIndexSettings& s, int64_t sequences) {
  RunIndexHeader h;
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.input = input;
  h.profile = static_cast<uint32_t>(s.profile);
  h.with_indicators = s.with_indicators;
  h.threshold = s.threshold;
  std::copy(default_min_amplitude_per_height().begin(), default_min_amplitude_per_height().end(), h.defaults);
  h.sequences = static_cast<uint64_t>(sequences);
  return h;
}

// Whether `found` was built for what `wanted` describes (counts aside).
bool answers_for(const RunIndexHeader& found, const RunIndexHeader& wanted) {
  return std::memcmp(found.magic, kMagic, sizeof kMagic) == 0 && found.version == kVersion &&
         found.min_run == wanted.min_run && found.input == wanted.input && found.profile == wanted.profile &&
         found.with_indicators == wanted.with_indicators && found.threshold == wanted.threshold &&
         std::equal(found.defaults, found.defaults + kNumPhraseTypes, wanted.defaults) &&
         found.sequences == wanted.sequences;
}

// A 64-bit hash of 8-byte words (every record and table is a multiple of 8
// bytes), fast enough to check each slice as it is read: a damaged index
// is found, not trusted.
uint64_t words_hash(const void* data, size_t bytes) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  uint64_t h = 0x9e3779b97f4a7c15ull ^ bytes;
  for (size_t i = 0; i + 8 <= bytes; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  // A tail shorter than a word (a path's last bytes), zero-padded.
  if (const size_t tail = bytes % 8) {
    uint64_t w = 0;
    std::memcpy(&w, p + bytes - tail, tail);
    h = (h ^ w) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  return h;
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

void write_all(std::FILE* f, const void* data, size_t bytes, const std::string& path) {
  if (bytes && std::fwrite(data, 1, bytes, f) != bytes) throw OutputError(path + ": cannot write the run index");
}

bool read_all(std::FILE* f, void* data, size_t bytes) { return !bytes || std::fread(data, 1, bytes, f) == bytes; }

struct FooterTables {
  std::vector<SequenceRunFacts> facts;
  std::vector<uint32_t> keys;      // column, at_margin per list
  std::vector<uint64_t> slices;    // first, count, hash per flush and list
};

uint64_t footer_hash(const FooterTables& t) {
  return words_hash(t.facts.data(), t.facts.size() * sizeof(SequenceRunFacts)) ^
         (words_hash(t.keys.data(), t.keys.size() * 4) * 3) ^ (words_hash(t.slices.data(), t.slices.size() * 8) * 5);
}

}  // namespace

static_assert(sizeof(SequenceRunFacts) == 7 * sizeof(double));
static_assert(sizeof(RunIndexHeader) == 152);  // docs/file-layouts.md

AmplitudeRun IndexedRun::run() const {
  const int64_t length = length_sign >> 1;
  return {static_cast<int8_t>(length_sign & 1 ? -1 : 1), {first, first + length - 1}, amplitude};
}

std::string run_index_path(const std::string& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path absolute = fs::absolute(input, ec);
  const fs::path folder = absolute.parent_path();
  if (!ec && ::access(folder.c_str(), W_OK) == 0) return input + ".kpindex";
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  fs::path cache = xdg && *xdg ? fs::path(xdg) : fs::path(home ? home : "/tmp") / ".cache";
  cache /= "kpe";
  fs::create_directories(cache, ec);
  char hash[17];
  const std::string name = absolute.string();
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(words_hash(name.data(), name.size())));
  return (cache / (std::string(hash) + "-" + absolute.filename().string() + ".kpindex")).string();
}

std::optional<RunIndex> RunIndex::open(const std::string& path, const std::string& input,
                                       const RunIndexSettings& settings, int64_t sequences) {
  const auto identity = identity_of(input);
  if (!identity) return std::nullopt;
  const File f(std::fopen(path.c_str(), "rb"));
  if (!f) return std::nullopt;
  RunIndexHeader h;
  if (!read_all(f.get(), &h, sizeof h) || !answers_for(h, header_for(*identity, settings, sequences)))
    return std::nullopt;
  // Every count is checked against the file's own size (and the lists
  // against those this input has) before it sizes anything: the header is
  // not hashed, so a crafted index must not choose an allocation.
  struct stat st {};
  if (::fstat(::fileno(f.get()), &st) != 0 || st.st_size < static_cast<off_t>(sizeof h)) return std::nullopt;
  const uint64_t body = static_cast<uint64_t>(st.st_size) - sizeof h;
  const uint64_t expected_lists = all_run_lists(Catalog::get(settings.profile), settings.with_indicators).size();
  if (h.lists != expected_lists || h.records > body / sizeof(IndexedRun) || h.flushes > body / (h.lists * 24 + 1))
    return std::nullopt;
  const uint64_t footer_bytes = h.sequences * sizeof(SequenceRunFacts) + h.lists * 8 + h.flushes * h.lists * 24;
  if (body != h.records * sizeof(IndexedRun) + footer_bytes) return std::nullopt;
  FooterTables t;
  t.facts.resize(h.sequences);
  t.keys.resize(2 * h.lists);
  t.slices.resize(3 * h.flushes * h.lists);
  if (std::fseek(f.get(), static_cast<long>(sizeof h + h.records * sizeof(IndexedRun)), SEEK_SET) != 0 ||
      !read_all(f.get(), t.facts.data(), t.facts.size() * sizeof(SequenceRunFacts)) ||
      !read_all(f.get(), t.keys.data(), t.keys.size() * 4) || !read_all(f.get(), t.slices.data(), t.slices.size() * 8) ||
      footer_hash(t) != h.footer_hash)
    return std::nullopt;
  RunIndex index;
  index.path_ = path;
  index.facts_ = std::move(t.facts);
  for (uint64_t k = 0; k < h.lists; ++k) index.lists_.push_back({static_cast<int>(t.keys[2 * k]), t.keys[2 * k + 1] != 0});
  // The slices tile the records in the order they were written, so the
  // runs a query reads add up to what the file holds.
  index.slices_.resize(h.flushes);
  uint64_t next = 0;
  for (uint64_t b = 0; b < h.flushes; ++b)
    for (uint64_t k = 0; k < h.lists; ++k) {
      const uint64_t* s = &t.slices[3 * (b * h.lists + k)];
      if (s[0] != next || s[1] > h.records - next) return std::nullopt;
      next += s[1];
      index.slices_[b].push_back({s[0], s[1], s[2]});
    }
  if (next != h.records) return std::nullopt;
  return index;
}

std::optional<std::vector<IndexedRun>> RunIndex::runs(const RunListKey& key) const {
  const auto at = std::find(lists_.begin(), lists_.end(), key);
  if (at == lists_.end()) return std::vector<IndexedRun>{};
  const size_t k = static_cast<size_t>(at - lists_.begin());
  uint64_t total = 0;
  for (const auto& flush : slices_) total += flush[k].count;
  std::vector<IndexedRun> out(total);
  const File f(std::fopen(path_.c_str(), "rb"));
  if (!f) return std::nullopt;
  size_t filled = 0;
  for (const auto& flush : slices_) {
    const Slice& s = flush[k];
    if (s.count == 0) continue;
    if (std::fseek(f.get(), static_cast<long>(sizeof(RunIndexHeader) + s.first * sizeof(IndexedRun)), SEEK_SET) != 0 ||
        !read_all(f.get(), out.data() + filled, s.count * sizeof(IndexedRun)) ||
        words_hash(out.data() + filled, s.count * sizeof(IndexedRun)) != s.hash)
      return std::nullopt;
    filled += s.count;
  }
  // The lists' runs end in time order within a sequence, and sequences come
  // in order, so slices concatenate in order.
  return out;
}

void RunIndex::build(const FindInput& input, const std::string& path, int64_t memory_budget) {
  const FindInputHeader& in = input.header();
  const std::string& source = input.options().input;
  const auto identity = identity_of(source);
  if (!identity) throw InputError(source + ": cannot read its size and time for the run index");
  if (in.names.size() >= (uint64_t{1} << 32) ||
      std::any_of(in.lengths.begin(), in.lengths.end(), [](int64_t n) { return n >= (int64_t{1} << 31); }))
    throw InputError(source + ": too many sequences or frames for a run index");
  RunIndexHeader h = header_for(*identity, {in.profile, in.threshold, in.with_indicators},
                                static_cast<int64_t>(in.names.size()));
  const std::vector<RunListKey> lists = all_run_lists(Catalog::get(in.profile), in.with_indicators);
  h.lists = lists.size();

  AtomicOutput output(path, /*force=*/true);
  File f(std::fopen(output.temp_path().c_str(), "wb"));
  if (!f) throw OutputError(path + ": cannot create the run index");
  write_all(f.get(), &h, sizeof h, path);

  FooterTables t;
  t.facts.resize(in.names.size());
  for (const RunListKey& k : lists) t.keys.insert(t.keys.end(), {static_cast<uint32_t>(k.column), k.at_margin});
  // The records of the runs that ended since the last flush, list by list;
  // flushed when they fill a quarter of the budget (the input's batches
  // take the rest).
  std::vector<std::vector<IndexedRun>> pending(lists.size());
  const uint64_t most = std::max<uint64_t>(1 << 16, static_cast<uint64_t>(memory_budget) / 4 / sizeof(IndexedRun));
  uint64_t held = 0;
  const auto flush = [&] {
    for (std::vector<IndexedRun>& runs : pending) {
      const size_t bytes = runs.size() * sizeof(IndexedRun);
      t.slices.insert(t.slices.end(), {h.records, runs.size(), words_hash(runs.data(), bytes)});
      write_all(f.get(), runs.data(), bytes, path);
      h.records += runs.size();
      runs = std::vector<IndexedRun>();
    }
    ++h.flushes;
    held = 0;
  };
  ColumnRunCollector collector(
      lists, in, CriterionSettings{}, kIndexMinRun,
      [&](size_t list, int64_t sequence, const AmplitudeRun& r) {
        pending[list].push_back({static_cast<uint32_t>(sequence), static_cast<uint32_t>(r.frames.first),
                                 static_cast<uint32_t>(r.frames.length() << 1 | (r.sign < 0)),
                                 static_cast<float>(r.amplitude)});
        if (++held >= most) flush();
      },
      [&](int64_t sequence, const SequenceRunFacts& facts) { t.facts[sequence] = facts; });
  int64_t total = 0;
  for (int64_t n : in.lengths) total += n;
  Progress progress("indexing runs", total, /*quiet=*/false, "frames");
  input.read([&](const FindPiece& piece) {
    collector.add(piece);
    progress.advance(piece.frames);
  });
  progress.finish();
  flush();
  write_all(f.get(), t.facts.data(), t.facts.size() * sizeof(SequenceRunFacts), path);
  write_all(f.get(), t.keys.data(), t.keys.size() * 4, path);
  write_all(f.get(), t.slices.data(), t.slices.size() * 8, path);
  h.footer_hash = footer_hash(t);
  if (std::fseek(f.get(), 0, SEEK_SET) != 0) throw OutputError(path + ": cannot write the run index");
  write_all(f.get(), &h, sizeof h, path);
  if (std::fclose(f.release()) != 0) throw OutputError(path + ": cannot write the run index");
  output.commit();
}

}  // namespace kpe
