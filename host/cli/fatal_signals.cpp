#include "host/cli/fatal_signals.h"

#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <exception>
#include <new>

#include "host/hdf5/live_temp_files.h"

namespace kpe::cli {
namespace {

constexpr int kFatalSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Async-signal-safe throughout. The signal is blocked while its handler
// runs, so the re-raised one takes effect, with the default action, on return.
void remove_temp_files_and_die(int signal_number) {
  remove_live_temp_files();
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  sigaction(signal_number, &default_action, nullptr);
  raise(signal_number);
}

// Writes without allocating: memory may be what ran out.
void write_error(const char* text) {
  const size_t length = std::strlen(text);
  for (size_t done = 0; done < length;) {
    const ssize_t n = ::write(2, text + done, length - done);
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

[[noreturn]] void terminate_in_one_line() {
  remove_live_temp_files();
  const char* what = "an error that could not be handled";
  try {
    if (const std::exception_ptr current = std::current_exception()) std::rethrow_exception(current);
  } catch (const std::bad_alloc&) {
    what = "out of memory (std::bad_alloc)";
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  write_error("kpe: ");
  // One line whatever the message holds: it is cut at its first newline.
  const char* end = std::strchr(what, '\n');
  if (end) {
    if (::write(2, what, static_cast<size_t>(end - what)) < 0) _exit(1);
  } else {
    write_error(what);
  }
  write_error("\n");
  _exit(1);
}

}  // namespace

void one_line_on_terminate() { std::set_terminate(terminate_in_one_line); }

void remove_temp_files_on_fatal_signals() {
  struct sigaction action {};
  action.sa_handler = remove_temp_files_and_die;
  sigemptyset(&action.sa_mask);
  for (int s : kFatalSignals) sigaddset(&action.sa_mask, s);
  for (int s : kFatalSignals) {
    struct sigaction previous {};
    sigaction(s, nullptr, &previous);
    if (previous.sa_handler != SIG_IGN) sigaction(s, &action, nullptr);
  }
}

}  // namespace kpe::cli
