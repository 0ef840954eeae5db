// The resumable corpus file of an import (PATH.partial, see CorpusWriter's
// create_resumable and reopen_resumable): a corpus that each checkpoint
// leaves valid and synced, the fingerprint of the import that writes it (in
// the group /resume, written once when the file is created) and the record
// of its last whole checkpoint (see resume_record_slots.h).
//
// A checkpoint writes the data, syncs it, then writes the record beside the
// one before and syncs that: an interruption leaves datasets longer than
// the record says (never shorter, as they only grow), datasets it does not
// count, and HDF5 structures half rewritten. So the file of a killed run is
// never written again: a resumed import copies what its record counts into
// a new file, in a contained child (see contained_call.h), which replaces
// it once whole. There HDF5 opens it with its end-of-allocation mark raised
// to the file's size (objects written before the mark was are read as
// "past end of allocation" otherwise), and /joints's extent is checked
// against the record and the file's size before it is read.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kpe {

// The group of the fingerprint, which a committed corpus never holds.
inline constexpr const char* kResumeGroupName = "resume";
// The most bytes of one /joints chunk a partial file may have: the writer
// that continues it buffers one chunk (the importer writes 4096 frames of
// J x 3 floats, 0.6 MB for 52 joints).
inline constexpr int64_t kMaxResumableChunkBytes = int64_t{64} << 20;

// What a resumable corpus file records besides the corpus: the lines that
// define its content (sources, options) and how many source items of the
// caller's walk are in it.
struct ResumeRecord {
  std::vector<std::string> fingerprint;
  int64_t done = 0;
};

// Where a resumed import copies PATH's partial file before it replaces it:
// ".NAME.copy" beside it (shorter than "NAME.partial", so it fits wherever
// that does).
std::string resumed_copy_path(const std::string& final_path);

// The record of PATH's partial file (see AtomicOutput's partial_path), read
// without changing the file; nullopt when there is none, an empty
// fingerprint and 0 done when it was interrupted before its first whole
// checkpoint (or as its commit began). InputError when it is not a
// partial file kpe can read.
std::optional<ResumeRecord> read_resume_record(const std::string& path);

}  // namespace kpe
