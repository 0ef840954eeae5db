// The resume record of a resumable corpus file (PATH.partial): what its last
// whole checkpoint holds. It lives in the file's HDF5 user block, bytes the
// library never touches, in two slots that checkpoints write in turn, each
// with a generation and a checksum. HDF5 rewrites its own metadata in place
// and in no guaranteed order, so a record kept in HDF5 objects can be torn
// by a kill (the red team's "address of object past end of allocation");
// a slot is written only after the data it counts is synced, and beside the
// slot of the checkpoint before, so whatever instant a kill comes one of
// the two is whole and the newest whole one is the record.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kpe {

// The user block of a resumable corpus file: two slots.
inline constexpr uint64_t kResumeUserBlockBytes = 4096;
inline constexpr uint64_t kResumeSlotBytes = kResumeUserBlockBytes / 2;

// A dataset as a checkpoint left it: its values ("joints": frames) and the
// address of its object header, by which it is opened again (the groups on
// the way to it may be what a killed run was rewriting).
struct RecordedDataset {
  std::string name;
  uint64_t count = 0;
  uint64_t address = 0;

  bool operator==(const RecordedDataset&) const = default;
};

struct RecordSlot {
  uint64_t generation = 0;  // 1 for a file's first checkpoint
  int64_t done = 0;         // the caller's items in the file
  uint64_t fingerprint_address = 0;
  // In the order the datasets first appeared.
  std::vector<RecordedDataset> datasets;
};

// One slot's bytes; Error when the record does not fit a slot (a writer
// with more added datasets, or longer names, than a resume record holds).
std::string encode_record_slot(const RecordSlot& slot);
// A slot's record; nullopt when its bytes are not a whole record (never
// written, torn, or not kpe's).
std::optional<RecordSlot> decode_record_slot(const std::string& bytes);

// What the user block of an open file says.
struct RecordSlots {
  std::optional<RecordSlot> newest;  // the whole record of the highest generation
  bool blank = true;                 // all zero: no checkpoint was ever written
};
// OutputError naming `context` when the file cannot be read.
RecordSlots read_record_slots(int fd, const std::string& context);
// Writes `slot` over the older of the two slots, then syncs the file.
void write_record_slot(int fd, const RecordSlot& slot, const std::string& context);
// Zeroes both slots and syncs: the file holds no record any more.
void clear_record_slots(int fd, const std::string& context);

}  // namespace kpe
