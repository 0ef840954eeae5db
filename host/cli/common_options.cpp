#include "host/cli/common_options.h"

#include "host/cli/commands.h"

namespace kpe::cli {
namespace {

int g_exit_status = 0;

}  // namespace

int exit_status() { return g_exit_status; }
void set_exit_status(int status) { g_exit_status = status; }

void add_common_options(CLI::App* sub, CommonOptions& o) {
  sub->add_option("--profile", o.profile, "phrase definitions: paper (default) or official (the released code)")
      ->check(CLI::IsMember({"paper", "official"}));
  sub->add_option("--threshold", o.threshold,
                  "class 0 below this |indicator| (default: paper 1e-4, official 1e-3)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--memory", o.memory_mb, "memory for batches in flight, MB (default 256)")
      ->check(CLI::Range(int64_t{16}, int64_t{1} << 20));
  sub->add_flag("-q,--quiet", o.quiet, "no progress bar");
}

}  // namespace kpe::cli
