// What defines the result of an import, as lines a person can read: the
// options that change the corpus, and every source file and the caption
// file it would be given, each with its size and modification time (UTC). A
// resumed import continues a partial corpus only when the lines are the
// same.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/import/captions.h"
#include "host/import/import_run.h"
#include "engine/import/source_files.h"

namespace kpe {

std::vector<std::string> import_fingerprint(const ImportRequest& request, std::span<const SourceFile> files,
                                            const CaptionSource& captions);

// Throws InputError "PARTIAL: another import (...)" naming the first line
// that differs.
void check_same_import(const std::string& partial, std::span<const std::string> recorded,
                       std::span<const std::string> current);

}  // namespace kpe
