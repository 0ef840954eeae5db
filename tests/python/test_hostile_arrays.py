"""Arrays built to mislead the module: a thread count the system cannot
start, views that declare far more than they hold, indices in a float dtype,
KP values that are no signs. Each gets a kpe.Error with one line naming the
argument and the problem, and nothing of the size declared is allocated."""
import os
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import kpe

PROMPT = "the person walks"


def run_limited(code, address_space=None):
    """Runs `code` in a fresh interpreter (RLIMIT_AS `address_space` bytes:
    None for the limit `code` sets itself); its stdout lines."""
    prelude = textwrap.dedent(f"""
        import resource, numpy as np, kpe
        def limit(n):
            resource.setrlimit(resource.RLIMIT_AS, (n, resource.getrlimit(resource.RLIMIT_AS)[1]))
        if {address_space!r} is not None:
            limit({address_space!r})
        def report(call):
            try:
                call()
                print("no error")
            except kpe.Error as e:
                print(type(e).__name__)
                print(str(e))
            print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
        """)
    done = subprocess.run([sys.executable, "-c", prelude + textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=300, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def expect_one_line(lines, cls, pattern, max_rss_kib=512 * 1024):
    """`lines` from report(): the class name, one message matching `pattern`,
    and the child's peak RSS under `max_rss_kib`."""
    assert len(lines) == 3, lines
    assert lines[0] == cls.__name__
    assert re.fullmatch(pattern, lines[1]), lines[1]
    assert int(lines[2]) < max_rss_kib


# ---- threads ----------------------------------------------------------------

@pytest.mark.parametrize("call", ["kpe.extract(np.zeros((40, 17, 3), np.float32), threads=1024)",
                                  f"kpe.kpg.evaluate(np.zeros((40, 17, 3), np.float32), [{PROMPT!r}], threads=1024)"])
def test_threads_the_system_refuses_are_a_device_error(call):
    # 1024 is within ThreadPool::kMaxThreads: what stops it is each worker's
    # stack (8 MiB of address space), here under a 1 GiB limit.
    context = "kpe.kpg.evaluate" if "kpg" in call else "kpe.extract"
    lines = run_limited(f"report(lambda: {call})", address_space=1 << 30)
    expect_one_line(lines, kpe.DeviceError, re.escape(context) +
                    r": threads: cannot start thread \d+ of 1024 \(ask for fewer threads\): .+")


def test_thread_counts_at_and_past_the_limit():
    joints = np.zeros((40, 17, 3), np.float32)
    assert kpe.extract(joints, threads=1024).shape == (40, 392)
    with pytest.raises(kpe.UsageError) as e:
        kpe.extract(joints, threads=1025)
    assert str(e.value) == "kpe.extract: threads: 1025 threads asked for; kpe runs at most 1024"
    with pytest.raises(kpe.UsageError) as e:
        kpe.extract(joints, threads=-2)
    assert str(e.value) == "kpe.extract: threads -2 is not a number of threads (None or 0: all cores)"


# ---- views that declare more than they hold ---------------------------------

BROADCAST = (r"kpe\.extract: joints is a broadcast view of {held} whose float32 copy would be {copy}, "
             r"more than the .+ of memory this process can use")


@pytest.mark.parametrize("dtype, held", [(np.float32, "12 bytes"), (np.float64, "24 bytes")])
def test_a_broadcast_view_beyond_memory_is_refused_before_copying(dtype, held):
    # 2e18 bytes as float32: more than any machine holds, refused from its shape.
    view = np.broadcast_to(np.zeros((1, 1, 3), dtype), (10**16, 17, 3))
    with pytest.raises(kpe.InputError) as e:
        kpe.extract(view)
    assert re.fullmatch(BROADCAST.format(held=held, copy=r"[0-9.]+ TiB \(2040000000000000000 bytes\)"), str(e.value))


def test_a_40_gb_broadcast_view_under_a_memory_limit():
    # The red team's view: 200 M frames of 12 bytes, 38 GiB as float32.
    lines = run_limited("report(lambda: kpe.extract(np.broadcast_to(np.zeros((1, 1, 3), np.float32), "
                        "(200_000_000, 17, 3))))", address_space=2 << 30)
    expect_one_line(lines, kpe.InputError,
                    BROADCAST.format(held="12 bytes", copy=re.escape("38.0 GiB (40800000000 bytes)")))


def test_a_copy_that_fits_the_limit_but_not_the_memory_left():
    # Limit the address space to 1.5 x what the interpreter maps now and ask
    # for a copy of 1 x: under the limit, so it is tried, and refused by
    # malloc; the MemoryError becomes the engine's one line.
    lines = run_limited("""
        size = int(open("/proc/self/statm").read().split()[0]) * resource.getpagesize()
        limit(size * 3 // 2)
        frames = size // (17 * 3 * 4)
        report(lambda: kpe.extract(np.broadcast_to(np.zeros((1, 1, 3), np.float32), (frames, 17, 3))))
        """)
    expect_one_line(lines, kpe.InputError, r"kpe\.extract: joints is a broadcast view of 12 bytes whose float32 copy "
                                           r"would be .+, which does not fit in the memory left")


def test_a_padded_broadcast_view_is_refused_before_its_sequences_are_copied():
    # Each padded row alone is a copy this process could hold (4 MiB); the
    # 4,096 of them gathered (16 GiB) are refused from their lengths, under a
    # 2 GiB limit, before any is converted.
    lines = run_limited("report(lambda: kpe.extract(np.broadcast_to(np.zeros((1, 1, 1, 3), np.float32), "
                        "(4096, 20_000, 17, 3)), lengths=[19_999] * 4096))", address_space=2 << 30)
    expect_one_line(lines, kpe.InputError, r"kpe\.extract: joints needs a float32 copy of 15\.[0-9] GiB \([0-9]+ bytes\), "
                                           r"more than the .+ of memory this process can use")


def test_a_small_broadcast_view_is_still_converted():
    pose = np.random.default_rng(1).normal(size=(1, 17, 3)).astype(np.float32)
    view = np.broadcast_to(pose, (40, 17, 3))
    assert kpe.extract(view).tobytes() == kpe.extract(np.ascontiguousarray(view)).tobytes()


# ---- indices in a float dtype -----------------------------------------------

JOINTS = np.zeros((60, 17, 3), np.float32)


@pytest.mark.parametrize("offsets, dtype", [(np.array([0, 30.0, 60.0]), "float64"), ([0, 30.5, 60], "float64"),
                                            (np.array([0, 30, 60], np.float32), "float32"),
                                            (np.array([False, True]), "bool")])
def test_offsets_that_are_not_integers_are_refused(offsets, dtype):
    with pytest.raises(kpe.InputError) as e:
        kpe.extract(JOINTS, offsets=offsets)
    assert str(e.value) == f"kpe.extract: offsets must be integers, not {dtype}"
    with pytest.raises(kpe.InputError) as e:
        kpe.kpg.evaluate(JOINTS, [PROMPT, PROMPT], offsets=offsets)
    assert str(e.value) == f"kpe.kpg.evaluate: offsets must be integers, not {dtype}"


def test_write_corpus_refuses_float_offsets_and_writes_nothing(tmp_path):
    path = tmp_path / "c.h5"
    with pytest.raises(kpe.InputError) as e:
        kpe.write_corpus(str(path), JOINTS, np.array([0.0, 30.7, 60.0]))
    assert str(e.value).endswith(": offsets must be integers, not float64") and "\n" not in str(e.value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("dtype", [np.int32, np.uint32, np.int16, np.uint64])
def test_every_integer_dtype_of_offsets_is_read(dtype):
    expected = kpe.extract(JOINTS, offsets=np.array([0, 30, 60]))
    assert kpe.extract(JOINTS, offsets=np.array([0, 30, 60], dtype)).tobytes() == expected.tobytes()


# ---- KP values that are no signs --------------------------------------------

@pytest.mark.parametrize("dtype, value, shown", [(np.int8, 7, "7"), (np.int8, -2, "-2"), (np.float64, 0.5, "0.5"),
                                                 (np.uint8, 255, "255"), (np.int16, 257, "257"),
                                                 (np.float32, np.nan, "nan")])
@pytest.mark.filterwarnings("ignore:invalid value encountered in cast")  # NumPy's, converting the NaN
def test_describe_refuses_values_outside_minus_one_to_one(dtype, value, shown):
    kp = np.zeros((40, 392), dtype)
    kp[3, 5] = value
    with pytest.raises(kpe.InputError) as e:
        kpe.describe(kp, criterion="sign")
    assert str(e.value) == f"kpe.describe: kp frame 3 column 5: {shown} is not a KP value (-1, 0 or 1)"


def test_describe_reads_signs_of_any_dtype_that_holds_them_exactly():
    kp = np.zeros((40, 392), np.int8)
    kp[10:20, 0], kp[5:30, 3] = 1, -1
    expected = kpe.describe(kp, criterion="sign")
    assert kpe.describe(kp.astype(np.float64), criterion="sign") == expected
    assert kpe.describe(kp.astype(np.int64).tolist(), criterion="sign") == expected


def test_decoder_lengths_and_labels_that_are_not_integers_are_refused():
    path = os.path.join(os.environ.get("KPE_DECODE_FIXTURES", ""), "d128_h4_l2_relu_pre_classes.h5")
    if not os.path.exists(path):
        pytest.skip(f"no fixture {path}")
    decoder = kpe.Decoder(path, device="cpu", threads=1)
    z = np.zeros((2, 128), np.float32)
    with pytest.raises(kpe.InputError) as e:
        decoder.decode(z, np.array([10.0, 12.5]), [0, 1])
    assert str(e.value) == "kpe.Decoder.decode: lengths must be integers, not float64"
    with pytest.raises(kpe.InputError) as e:
        decoder.decode(z, [10, 12], np.array([0.0, 1.0], np.float32))
    assert str(e.value) == "kpe.Decoder.decode: y must be integers, not float32"
    assert decoder.decode(z, np.array([10, 12], np.int32), np.array([0, 1], np.uint8))["out"].shape[0] == 22
