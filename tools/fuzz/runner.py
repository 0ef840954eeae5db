"""One kpe run under limits, measured (peak RSS, wall time) and judged."""

import os
import resource
import signal
import subprocess
import time
from dataclasses import dataclass, field

MB = 1 << 20
USAGE_HINT = "Run with --help for more information."

# Faults: what a run must never do. Each is counted and its mutant kept.
FAULTS = ("crash", "hang", "over-budget", "leftover", "multiline", "raw-output", "bad-output", "accepted-invalid",
          "refused-valid")


class Invalid(str):
    """What a generator returns for a mutant kpe must refuse (an fps of
    NaN, a KP value of 2, a NUL in a name): exit 0 on it is the fault
    "accepted-invalid". `only`: the subcommands that must refuse it (all
    when None), as for duplicate names, which `extract` refuses and `info`
    may show."""

    def __new__(cls, text, only=None):
        invalid = str.__new__(cls, text)
        invalid.only = only
        return invalid

    def refused_by(self, cmd):
        return self.only is None or cmd[1] in self.only


class Valid(str):
    """What a generator returns for a mutant kpe must accept (a BVH with a
    UTF-8 BOM or CR-only line ends): a refusal is the fault "refused-valid"."""


@dataclass
class Limits:
    address_space: int = 2048 * MB  # RLIMIT_AS of the child: a blow-up is ENOMEM, not the machine's memory
    file_size: int = 512 * MB       # RLIMIT_FSIZE: an output blow-up is SIGXFSZ, not the disk
    timeout: float = 40.0           # killed past this: a hang
    time_budget: float = 20.0       # slower than this: over budget
    memory_budget: int = 512 * MB   # peak RSS for an input under small_input
    small_input: int = 10 * MB

    def memory_budget_for(self, input_bytes):
        """512 MB for an input under 10 MB; 50 times the input above (a reader may hold a few copies)."""
        return self.memory_budget if input_bytes < self.small_input else max(self.memory_budget, 50 * input_bytes)


@dataclass
class Run:
    cmd: list
    code: object          # exit status, -signal, or None when killed as a hang
    err: str
    out: bytes
    peak_rss: int         # bytes, of kpe and the children it waited for (wait4's ru_maxrss)
    wall: float           # seconds
    faults: list = field(default_factory=list)
    notes: list = field(default_factory=list)


def run_kpe(cmd, cwd, limits):
    """Runs cmd in its own session under the limits; waits with wait4 for its rusage."""
    def child_limits():
        os.setsid()
        resource.setrlimit(resource.RLIMIT_AS, (limits.address_space, limits.address_space))
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.file_size, limits.file_size))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    env = dict(os.environ, LP_NUM_THREADS="1")
    err_path, out_path = os.path.join(cwd, "..", "stderr.txt"), os.path.join(cwd, "..", "stdout.txt")
    with open(err_path, "wb") as err_file, open(out_path, "wb") as out_file:
        start = time.monotonic()
        proc = subprocess.Popen(cmd, cwd=cwd, stdin=subprocess.DEVNULL, stdout=out_file, stderr=err_file,
                                preexec_fn=child_limits, env=env)
        code, rusage = None, None
        while True:
            pid, status, rusage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                code = os.waitstatus_to_exitcode(status)
                break
            if time.monotonic() - start > limits.timeout:
                os.killpg(proc.pid, signal.SIGKILL)
                _, _, rusage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.005)
        wall = time.monotonic() - start
        proc.returncode = code if code is not None else -signal.SIGKILL  # reaped here, not by Popen
    with open(err_path, "rb") as f:
        err = f.read().decode("utf-8", "replace")
    with open(out_path, "rb") as f:
        out = f.read(1 << 20)
    return Run(cmd, code, err, out, rusage.ru_maxrss * 1024, wall)


def unsafe_bytes(data):
    """Control bytes a terminal acts on (ESC, CSI, BEL, backspace, bare CR...), or None."""
    for byte in set(data):
        if byte < 0x20 and byte not in (0x09, 0x0A) or byte == 0x7F:
            return byte
    text = data.decode("utf-8", "replace")
    if "\x9b" in text or "\x9d" in text:  # C1 CSI / OSC
        return 0x9B
    return None


def judge(run, input_bytes, out_dir, limits, expected_files=()):
    """Fills run.faults: what this run did wrong."""
    if run.code is None:
        run.faults.append("hang")
    elif run.code == -signal.SIGXFSZ:
        run.faults.append("over-budget")
        run.notes.append("output over %d MB (SIGXFSZ)" % (limits.file_size // MB))
    elif run.code < 0:
        run.faults.append("crash")
        run.notes.append("signal %s" % signal.Signals(-run.code).name)
    over = []
    budget = limits.memory_budget_for(input_bytes)
    if run.peak_rss > budget:
        over.append("peak RSS %d MB over %d MB" % (run.peak_rss // MB, budget // MB))
    if run.code is not None and run.wall > limits.time_budget:
        over.append("%.1f s over %.0f s" % (run.wall, limits.time_budget))
    if "out of memory" in run.err and input_bytes < limits.small_input:
        over.append("out of memory under a %d MB address-space limit" % (limits.address_space // MB))
    if over:
        run.notes += over
        if "over-budget" not in run.faults:
            run.faults.append("over-budget")
    if run.code is not None and run.code > 0:
        left = [f for f in os.listdir(out_dir) if f not in expected_files]
        if left:
            run.faults.append("leftover")
            run.notes.append("left: %s" % ", ".join(sorted(left)))
        # '\n' only: splitlines() also splits at the control bytes a flip puts into a quoted token.
        # CLI11's usage errors add "Run with --help for more information." by design.
        lines = [line for line in run.err.split("\n") if line.strip() and line != USAGE_HINT]
        if len(lines) > 1:
            run.faults.append("multiline")
        byte = unsafe_bytes(run.err.encode("utf-8", "replace"))
        if byte is not None:
            run.faults.append("raw-output")
            run.notes.append("byte 0x%02x on stderr" % byte)
    byte = unsafe_bytes(run.out)
    if byte is not None:
        run.faults.append("raw-output")
        run.notes.append("byte 0x%02x on stdout" % byte)
    run.faults = list(dict.fromkeys(run.faults))
