// Each subcommand registers its options and a callback on the CLI11 app, in a
// file of its own (extract_command.cpp, ...). A callback reports failure
// through set_exit_status() (kpe::Error propagates to main, which prints it
// as one line).
#pragma once

#include <CLI/CLI.hpp>

namespace kpe::cli {

void add_extract_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_sample_command(CLI::App& app);
void add_decode_command(CLI::App& app);
void add_encode_command(CLI::App& app);
void add_reconstruct_command(CLI::App& app);
void add_interpolate_command(CLI::App& app);
void add_modify_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_kpg_command(CLI::App& app);
void add_describe_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_find_command(CLI::App& app);

// The status the run ends with (verify sets 1 when the paths disagree).
int exit_status();
void set_exit_status(int status);

}  // namespace kpe::cli
