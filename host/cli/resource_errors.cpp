#include "host/cli/resource_errors.h"

#include <new>
#include <stdexcept>
#include <system_error>

namespace kpe::cli {
namespace {

std::optional<std::string> problem(const std::exception& e) {
  const std::string what = e.what();
  if (dynamic_cast<const std::bad_alloc*>(&e)) return "out of memory (" + what + ")";
  if (dynamic_cast<const std::length_error*>(&e))
    return "out of memory: a size beyond what memory can hold (" + what + ")";
  if (dynamic_cast<const std::system_error*>(&e)) return "system error: " + what;
  return std::nullopt;
}

// "extract c.h5 -o kp.h5": the subcommand with its positional arguments and
// its output, the files a user would look for in the message.
std::string command_and_files(const CLI::App& app) {
  std::string text;
  for (const CLI::App* sub : app.get_subcommands()) {
    text += sub->get_name();
    for (const CLI::Option* option : sub->get_options()) {
      if (option->count() == 0) continue;
      const bool output = option->check_lname("output");
      if (!option->get_positional() && !output) continue;
      if (output) text += " -o";
      for (const std::string& value : option->results()) text += " " + value;
    }
  }
  return text;
}

}  // namespace

std::optional<std::string> resource_error_line(const CLI::App& app, const std::exception& e) {
  const std::optional<std::string> what = problem(e);
  if (!what) return std::nullopt;
  return command_and_files(app) + ": " + *what;
}

}  // namespace kpe::cli
