// The run index of `kpe find`: every column's runs of an input, built once
// (on the first query over the input) so that a later query reads only its
// columns' runs instead of every frame.
//
// Where: INPUT.kpindex beside the input when its folder is writable, else
// $XDG_CACHE_HOME/kpe/ (default ~/.cache/kpe/) under a name made of the
// input's absolute path's hash and its file name. The index records the
// input's size, modification time, inode and device and the settings it
// was built with (profile, threshold, indicators, the default minimum
// amplitudes, the shortest run kept): any difference, or an index that is
// not whole (a size that disagrees with its tables, a hash that does not
// match), is rebuilt, never trusted. Written atomically (AtomicOutput).
//
// Layout (little-endian; docs/file-layouts.md):
//   header   RunIndexHeader (fixed size)
//   records  IndexedRun[records], in slices: each flush of the build
//            writes, list by list, the runs that ended since the last one
//   footer   per sequence: height, intensity[6] (f64 x 7); per list: its
//            column and whether at_margin (u32 x 2); per flush and list:
//            the slice's first record, its count and hash (u64 x 3)
// Size: 16 bytes per run of at least kIndexMinRun frames and 56 bytes per
// sequence. On real motion at threshold 1e-4 (the training split's KP):
// 278 bytes a frame for the class lists, 353 with indicators (the relations
// at their margin too), against 99 bytes a frame of compressed /kp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/find/column_runs.h"

namespace kpe {

// The shortest run the index keeps: queries with a shorter --min-run scan
// the input.
inline constexpr int kIndexMinRun = 3;

std::string run_index_path(const std::string& input);

// Settings an index answers for; an index built under others is stale.
struct RunIndexSettings {
  Profile profile = Profile::paper;
  double threshold = 1e-4;
  bool with_indicators = false;
};

// A run of one list as stored, with the sequence it belongs to.
struct IndexedRun {
  uint32_t sequence = 0;
  uint32_t first = 0;
  uint32_t length_sign = 0;  // length << 1 | (sign < 0)
  float amplitude = 0.0f;
  AmplitudeRun run() const;
};
static_assert(sizeof(IndexedRun) == 16);

class RunIndex {
 public:
  // The valid index of `input` at `path` or nullopt: none, stale (another
  // input identity or other settings) or damaged.
  static std::optional<RunIndex> open(const std::string& path, const std::string& input,
                                      const RunIndexSettings& settings, int64_t sequences);
  // Builds the index of `input` (streamed, memory: the budget's records at
  // a time) and writes it at `path`, replacing a stale one.
  static void build(const FindInput& input, const std::string& path, int64_t memory_budget);

  const std::vector<SequenceRunFacts>& facts() const { return facts_; }
  // The runs of list `key`, in time order by sequence; nullopt when a slice
  // is damaged (its hash disagrees): the caller rebuilds.
  std::optional<std::vector<IndexedRun>> runs(const RunListKey& key) const;

 private:
  struct Slice {
    uint64_t first = 0, count = 0, hash = 0;
  };
  std::string path_;
  std::vector<SequenceRunFacts> facts_;
  std::vector<RunListKey> lists_;
  std::vector<std::vector<Slice>> slices_;  // [flush][list]
};

}  // namespace kpe
