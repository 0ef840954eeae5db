// What the kpe binary does on SIGINT, SIGTERM and SIGHUP: remove the
// temporary outputs being written (live_temp_files.h), then die of the same
// signal, so that the shell reports 128+signal and a script's loop stops as
// it would for any interrupted program.
#pragma once

namespace kpe::cli {

// Installs the handlers; a signal that is ignored at start (nohup, a
// background job) stays ignored.
void remove_temp_files_on_fatal_signals();

}  // namespace kpe::cli
