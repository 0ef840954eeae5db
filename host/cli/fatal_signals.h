// What the kpe binary does on SIGINT, SIGTERM and SIGHUP: remove the
// temporary outputs being written (live_temp_files.h), then die of the same
// signal, so that the shell reports 128+signal and a script's loop stops as
// it would for any interrupted program.
#pragma once

namespace kpe::cli {

// Installs the handlers; a signal that is ignored at start (nohup, a
// background job) stays ignored.
void remove_temp_files_on_fatal_signals();

// What the binary does when an exception cannot be caught: one thrown where
// none may pass (a destructor that allocates, such as a large JSON tree's,
// while an out-of-memory error unwinds) calls std::terminate, whose default
// prints two lines and aborts. Instead: the temporary outputs are removed,
// one line is printed ("kpe: out of memory (std::bad_alloc)", or the
// exception's own message) and the status is 1, as for a caught one.
void one_line_on_terminate();

}  // namespace kpe::cli
