#include "host/cli/fatal_signals.h"

#include <signal.h>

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

}  // namespace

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
