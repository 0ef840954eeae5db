// The kpe command line: import, extract, verify, info, sample, kpg, describe, find, view, decode, encode.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/cli/commands.h"
#include "host/cli/fatal_signals.h"
#include "host/cli/resource_errors.h"
#include "host/hdf5/h5.h"

int main(int argc, char** argv) {
  kpe::skip_hdf5_cleanup_at_exit();
  kpe::cli::remove_temp_files_on_fatal_signals();
  kpe::cli::one_line_on_terminate();
  CLI::App app{"kpe: the Kinematic Phrase Engine (motion -> Kinematic Phrases)"};
  app.set_version_flag("--version", std::string("kpe ") + KPE_VERSION);
  app.require_subcommand(1);
  kpe::cli::add_import_command(app);
  kpe::cli::add_extract_command(app);
  kpe::cli::add_verify_command(app);
  kpe::cli::add_info_command(app);
  kpe::cli::add_sample_command(app);
  kpe::cli::add_kpg_command(app);
  kpe::cli::add_describe_command(app);
  kpe::cli::add_find_command(app);
  kpe::cli::add_view_command(app);
  kpe::cli::add_decode_command(app);
  kpe::cli::add_encode_command(app);
  kpe::cli::add_reconstruct_command(app);
  kpe::cli::add_interpolate_command(app);
  kpe::cli::add_modify_command(app);
  kpe::cli::add_export_command(app);
  // Error lines stay one line whatever the input held (see one_line); CLI11
  // quotes the arguments it refuses, and a path may hold a newline.
  app.failure_message([](const CLI::App* a, const CLI::Error& e) {
    return kpe::one_line(e.what()) + CLI::FailureMessage::simple(a, e).substr(std::strlen(e.what()));
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    const std::optional<std::string> resource = kpe::cli::resource_error_line(app, e);
    std::fprintf(stderr, "kpe: %s\n", kpe::one_line(resource ? *resource : e.what()).c_str());
    return 1;
  }
  return kpe::cli::exit_status();
}
