// LD_PRELOAD library for the kill-at-every-step tests of the resumable
// import: it counts the writes (write, pwrite) a process makes to files
// whose name ends in ".partial" and SIGKILLs the process at the
// KPE_KILL_AT_WRITE-th, before it is made (with KPE_KILL_TEARS=1, after
// only its first half is written, as a multi-page write can be torn).
// KPE_STOP_AT_WRITE=N stops the process (SIGSTOP) before its N-th write
// instead, so that a test can run another import beside a live one. KPE_KILL_AT_WRITE
// unset: it only counts, and at exit writes the count to the file named by
// KPE_COUNT_WRITES_TO (if set), so that a test knows how many instants there
// are to kill at.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long writes_seen = 0;

static int is_partial(int fd) {
  char link[64], target[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n < 8) return 0;
  target[n] = '\0';
  return strcmp(target + n - 8, ".partial") == 0;
}

// 1 when this write to `fd` is the one to die in (after writing `*torn` bytes).
static int dies_here(int fd, size_t size, size_t* torn) {
  if (!is_partial(fd)) return 0;
  ++writes_seen;
  const char* stop = getenv("KPE_STOP_AT_WRITE");
  if (stop && atol(stop) == writes_seen) raise(SIGSTOP);
  const char* at = getenv("KPE_KILL_AT_WRITE");
  if (!at || atol(at) != writes_seen) return 0;
  const char* tears = getenv("KPE_KILL_TEARS");
  *torn = tears && strcmp(tears, "1") == 0 ? size / 2 : 0;
  return 1;
}

static void die(void) {
  raise(SIGKILL);
  _exit(137);
}

ssize_t write(int fd, const void* buf, size_t size) {
  static ssize_t (*real)(int, const void*, size_t);
  if (!real) real = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  size_t torn;
  if (dies_here(fd, size, &torn)) {
    if (torn > 0) real(fd, buf, torn);
    die();
  }
  return real(fd, buf, size);
}

ssize_t pwrite(int fd, const void* buf, size_t size, off_t offset) {
  static ssize_t (*real)(int, const void*, size_t, off_t);
  if (!real) real = (ssize_t(*)(int, const void*, size_t, off_t))dlsym(RTLD_NEXT, "pwrite");
  size_t torn;
  if (dies_here(fd, size, &torn)) {
    if (torn > 0) real(fd, buf, torn, offset);
    die();
  }
  return real(fd, buf, size, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t size, off_t offset) { return pwrite(fd, buf, size, offset); }

__attribute__((destructor)) static void report_count(void) {
  const char* to = getenv("KPE_COUNT_WRITES_TO");
  if (!to) return;
  FILE* out = fopen(to, "w");
  if (!out) return;
  fprintf(out, "%ld\n", writes_seen);
  fclose(out);
}
