// What kpe reconstruct, interpolate and modify share: the corpus, -o, --model,
// --device, --batch, --threads, --force, --quiet, and the summary line.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>

#include "host/joint/joint_run.h"

namespace kpe::cli {

// The subcommand `name`, its shared options on `request`, and its callback
// (run_joint, then the summary on stdout).
CLI::App* add_joint_subcommand(CLI::App& app, const char* name, const char* description,
                               const std::shared_ptr<JointRequest>& request);

}  // namespace kpe::cli
