// `kpe import`: motion files of many formats -> one motion corpus, streamed
// through the corpus writer with bounded memory. Files are read on the
// thread pool, a window at a time, and appended in the walk's order; a bad
// file, or a sequence that cannot be a person's motion, is listed (and
// stored in /import_errors) and the import goes on, unless `strict`.
//
// A resumable import (`resume`) writes OUTPUT.partial, a valid corpus at
// every checkpoint (every `checkpoint_files` files, or every 2 seconds)
// with a record of the files done and of what defines the import (see
// import_fingerprint.h); run again with the same sources and options, it
// continues from the last checkpoint and gives the corpus one uninterrupted
// run would have written.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/import/import_options.h"

namespace kpe {

// What an import stores beside the corpus (string datasets, absent when
// empty): the files that failed and why, row for row; the decisions it took
// (BVH units guessed, ...), each once; and, when some motion has more than
// one caption, every caption of each sequence, one a line ([N], /texts
// holds the first).
inline constexpr const char* kImportErrorNames = "import_errors/names";
inline constexpr const char* kImportErrorReasons = "import_errors/reasons";
inline constexpr const char* kImportNotes = "import_notes";
inline constexpr const char* kTextsAll = "texts_all";

struct ImportRequest {
  std::vector<std::string> sources;
  std::string output;
  ImportOptions options;
  std::string texts;  // --texts DIR|FILE; empty: a .txt beside each motion
  bool strict = false;
  // Each sequence must pass the plausibility checks (motion_plausibility.h)
  // or is a bad file; --no-sanity imports them unchecked.
  bool check_plausibility = true;
  bool force = false;    // replace OUTPUT; without `resume` also remove OUTPUT.partial
  bool resume = false;   // continue OUTPUT.partial, or start one
  int64_t checkpoint_files = 10000;  // files between checkpoints at most (also every 2 s)
  // Called after each window of files read, with the files of the walk done
  // so far; tests end the process there to interrupt an import.
  std::function<void(int64_t files_done)> after_files;
  bool quiet = false;
  int threads = 0;  // 0: all cores
};

struct ImportFailure {
  std::string name;    // corpus name the file would have had
  std::string reason;  // the one-line error
};

struct ImportSummary {
  int64_t files = 0, sequences = 0, frames = 0;
  std::string skeleton;
  std::vector<ImportFailure> failures;
  std::vector<std::string> notes;  // unit guesses and other decisions, each once
  double seconds = 0;
  int64_t resumed_files = 0;  // files a resumed import found already done
  // Without `resume`: a partial file of an interrupted import that was left as it is.
  std::optional<std::string> partial_left;
};

ImportSummary run_import(const ImportRequest& request);

}  // namespace kpe
