// The one line kpe prints when the machine's resources fail a command.
// std::bad_alloc, std::length_error (a size beyond what memory can hold) and
// std::system_error (a thread, lock or file call the system refused) can come
// from any depth and any thread of a run and name no file; the line names
// the command and its files instead:
//
//   extract c.h5 -o kp.h5: out of memory (std::bad_alloc)
//   extract c.h5 -o kp.h5: system error: cannot start thread 126 of 1000 (ask
//     for fewer threads): Resource temporarily unavailable
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <optional>
#include <string>

namespace kpe::cli {

// The line for `e` raised while `app` ran its subcommand, or nullopt when
// `e` is not a resource failure.
std::optional<std::string> resource_error_line(const CLI::App& app, const std::exception& e);

}  // namespace kpe::cli
