#!/usr/bin/env python3
"""kpe.extract from Python: the overhead of one call on one 120-frame
sequence, the throughput on a batch of 4,096 such sequences, two loader
threads against one after the other and a Python loop running beside an
extraction (the GIL is released), and, with
--released DIR (a checkout of Foruck/Kinematic-Phrases, whose kp.py is the
released PyTorch extraction), the same arrays through its JOI2KP.

Checks before timing (exit 1 with one line on failure): the batch equals its
sequences extracted one by one, and, with the released code, agrees with it
on at least 99% of the KP cells (profile "official", the released
definitions and threshold).

  PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_extract.py [--quick] [--released DIR]
"""
import argparse
import os
import statistics
import sys
import threading
import time

import numpy as np

import kpe
from released_kp import load_released

SMPLX_JOINTS = 25  # the released JOI2KP indexes the first 25 SMPL-X joints


def motion(rng, sequences, frames):
    """A ragged batch of smooth random SMPL-X-25 motion, metres, z up, 30 fps."""
    base = rng.normal(0.0, 0.4, size=(sequences, 1, SMPLX_JOINTS, 3))
    steps = rng.normal(0.0, 0.01, size=(sequences, frames, SMPLX_JOINTS, 3))
    joints = (base + np.cumsum(steps, axis=1)).astype(np.float32).reshape(-1, SMPLX_JOINTS, 3)
    return np.ascontiguousarray(joints), np.arange(sequences + 1, dtype=np.int64) * frames


def best_of(repeats, f):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def fail(message):
    print(f"bench_python_extract: {message}")
    sys.exit(1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, for CTest")
    parser.add_argument("--released", help="checkout of Foruck/Kinematic-Phrases (kp.py)")
    parser.add_argument("--sequences", type=int, default=4096)
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--device", default="cpu")
    args = parser.parse_args()
    if args.quick:
        args.sequences, args.repeats = 64, 1
    rng = np.random.default_rng(1)
    joints, offsets = motion(rng, args.sequences, args.frames)
    one = joints[: args.frames]
    frames = int(offsets[-1])
    kw = dict(skeleton="smplx", profile="official", device=args.device)

    batch = kpe.extract(joints, offsets=offsets, **kw)
    for n in range(min(args.sequences, 16)):
        single = kpe.extract(joints[offsets[n]:offsets[n + 1]], **kw)
        if single.tobytes() != batch[offsets[n]:offsets[n + 1]].tobytes():
            fail(f"sequence {n} extracted alone differs from the batch")

    released, why = load_released(args.released) if args.released else (None, "no --released DIR")
    if released:
        torch, model = released
        agree = total = 0
        with torch.no_grad():
            for n in range(min(args.sequences, 64)):
                want = model(torch.from_numpy(joints[offsets[n]:offsets[n + 1]])).numpy().astype(np.int8)
                got = batch[offsets[n]:offsets[n + 1]]
                agree += int((want == got).sum())
                total += want.size
        if agree < 0.99 * total:
            fail(f"agrees with the released JOI2KP on {agree / total:.4%} of the KP cells only")
        print(f"check: agrees with the released JOI2KP on {agree / total:.4%} of KP cells (64 sequences)")

    calls = 50 if args.quick else 2000
    per_call = []
    for _ in range(3):
        t = time.perf_counter()
        for _ in range(calls):
            kpe.extract(one, threads=1, **kw)
        per_call.append((time.perf_counter() - t) / calls)
    print(f"one {args.frames}-frame sequence, smplx, {args.device}, threads=1: {min(per_call) * 1e6:.1f} us per call")
    kp17 = np.ascontiguousarray(one[:, :17])
    t = time.perf_counter()
    for _ in range(calls):
        kpe.extract(kp17, threads=1, device=args.device)
    print(f"one {args.frames}-frame sequence, kp17 (read in place), {args.device}, threads=1: "
          f"{(time.perf_counter() - t) / calls * 1e6:.1f} us per call")

    seconds = best_of(args.repeats, lambda: kpe.extract(joints, offsets=offsets, **kw))
    print(f"batch of {args.sequences} x {args.frames} frames, {args.device}, all cores: {seconds * 1e3:.1f} ms "
          f"({frames / seconds / 1e6:.2f} M frames/s)")

    # Two data-loader threads, each extracting half the batch on one core,
    # against the same two halves one after the other.
    half = args.sequences // 2
    halves = [(joints[: offsets[half]], offsets[: half + 1]),
              (joints[offsets[half]:], offsets[half:] - offsets[half])]
    work = lambda h: kpe.extract(h[0], offsets=h[1], threads=1, **kw)  # noqa: E731
    sequential = best_of(args.repeats, lambda: [work(h) for h in halves])

    def in_threads():
        threads = [threading.Thread(target=work, args=(h,)) for h in halves]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    parallel = best_of(args.repeats, in_threads)
    print(f"two halves, threads=1 each: one after the other {sequential * 1e3:.1f} ms, two Python threads "
          f"{parallel * 1e3:.1f} ms ({sequential / parallel:.2f}x on {os.cpu_count()} cores)")

    # The main thread's Python loop while another thread extracts: with the
    # GIL held for the call it could not run at all; released, it keeps its
    # pace (less what the extraction takes of the cores).
    def loop_rate(busy):
        count, t = 0, time.perf_counter()
        while busy():
            count += 1
        return count / (time.perf_counter() - t)
    idle_until = time.perf_counter() + 0.2
    idle = loop_rate(lambda: time.perf_counter() < idle_until)
    worker = threading.Thread(target=lambda: kpe.extract(joints, offsets=offsets, threads=1, **kw))
    worker.start()
    during = loop_rate(worker.is_alive)
    worker.join()
    print(f"main-thread Python loop during an extraction in another thread: {during / idle:.0%} of its idle rate "
          f"(load average {os.getloadavg()[0]:.1f})")

    if not released:
        print(f"released PyTorch extraction skipped: {why}")
        return
    with torch.no_grad():
        t_one = torch.from_numpy(one)
        model(t_one)
        t = time.perf_counter()
        torch_calls = max(calls // 10, 10)
        for _ in range(torch_calls):
            model(t_one)
        print(f"released JOI2KP, one {args.frames}-frame sequence (torch {torch.__version__}, "
              f"{torch.get_num_threads()} threads): {(time.perf_counter() - t) / torch_calls * 1e6:.1f} us per call")
        # Its forward takes one sequence: the batch is a loop over them.
        sequences = [torch.from_numpy(joints[offsets[n]:offsets[n + 1]]) for n in range(args.sequences)]
        seconds = best_of(max(1, args.repeats // 2), lambda: [model(s) for s in sequences])
        print(f"released JOI2KP, batch of {args.sequences} x {args.frames} frames: {seconds * 1e3:.1f} ms "
              f"({frames / seconds / 1e6:.2f} M frames/s)")


if __name__ == "__main__":
    main()
