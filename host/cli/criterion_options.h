// --criterion and --min-amplitude (amplitude_criterion.h), for the commands
// that count phrase runs.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "engine/kpg/amplitude_criterion.h"

namespace kpe::cli {

struct CriterionOptions {
  std::string criterion;
  std::vector<std::string> min_amplitude;  // TYPE=VALUE each
};

// Adds the two options, `fallback` being the criterion without --criterion;
// `effect` (if any) ends --criterion's help: what it decides in that command.
void add_criterion_options(CLI::App* sub, CriterionOptions& o, Criterion fallback, const std::string& effect = {});
// The settings the options give (min_run as given): InputError naming the
// option for a bad value.
CriterionSettings criterion_settings(const CriterionOptions& o, int min_run);

}  // namespace kpe::cli
