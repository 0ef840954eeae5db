#!/usr/bin/python3
"""The motion-KP joint space's measurements on the test split (issue 20, item 5).

  PYTHONPATH=build/python /usr/bin/python3 bench/joint_space_measurements.py \\
    --test test.h5 --test-kp test_kp.h5 --train train.h5 --model models/joint_space.h5 \\
    [--dataset2 DIR] [--kpe build/kpe] [--seed 0] [--edits 120] [--throughput-clips 1000]
  ... --quick --test CORPUS --model TINY.h5   (CTest: a few clips, the split unchecked)

Checks its inputs first (bench/joint_space_inputs.py: the test corpus is exactly
the test split and shares no name with the training corpus; the KP file is kpe
extract's of it; the model has the four networks and the representation's
attributes), then measures, on the input's 30 fps frames:
- interpolation, 50% of the model's frames masked at random (seeded; each as its
  two 30 fps frames): MPJPE (mm) over the masked frames for `kpe interpolate`,
  linear interpolation of the known frames, the nearest known frame, the motion
  VAE alone (D_m([E_m(corrupted motion)]), seams joined as kpe joins them) and
  the same pipeline in PyTorch; the share of the masked frames' KP cells (KP
  extracted from the output, the skeleton's phrases) equal to the ground truth's;
- reconstruction: MPJPE through z_m (`kpe reconstruct`); KP class accuracy
  through z_p (`kpe reconstruct --kp`) against the majority class of each
  column (of the training KP; of the test KP beside it);
- modification: edits of one phrase, one sign, 20-60 frames, on distinct test
  clips (bench/joint_space_edits.py): the share whose output holds the edited
  class for 5 consecutive frames inside the span, MPJPE outside the spans;
- throughput: `kpe interpolate` of THROUGHPUT_CLIPS clips (the test clips
  repeated) on the CPU and on Vulkan (lavapipe here) against the PyTorch
  pipeline (bench/joint_space_torch.py, 2 threads, without the OPENBLAS_*
  overrides), clips/s.
Prints the figures as markdown tables (--markdown FILE: also into FILE) and one
JSON line. The kpe figures need a kpe with the joint-space
commands; without them those rows say so and the rest is measured. Exit 1 with
one line on a bad input or a failed check (kpe's known frames not the input's,
kpe's reconstruction not PyTorch's within 1e-3 m); 77 with --quick when the
inputs are absent."""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import kpe  # noqa: E402
import joint_space_edits as edits_  # noqa: E402
import joint_space_inputs as inputs  # noqa: E402
import joint_space_motion as motion  # noqa: E402
from joint_space_kpe import Commands  # noqa: E402
from joint_space_torch import Networks, run  # noqa: E402

AGREEMENT_M = 1e-3  # kpe's reconstruction against PyTorch's, per joint


def parse(argv):
    p = argparse.ArgumentParser(prog="joint_space_measurements.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--test", required=True, help="the test corpus (tools/prepare_joint_space_data.sh's test.h5)")
    p.add_argument("--test-kp", help="its KP (test_kp.h5); with --quick extracted here when absent")
    p.add_argument("--train", help="the training corpus, to check that no test file is in it")
    p.add_argument("--train-kp", help="its KP: the majority class of each column (default: beside --train)")
    p.add_argument("--model", required=True)
    p.add_argument("--dataset2", help="dataset-2's data folder: the test corpus must hold exactly its test-split files")
    p.add_argument("--kpe", default=os.path.join(HERE, "..", "build", "kpe"))
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--mask-ratio", type=float, default=0.5)
    p.add_argument("--edits", type=int, default=120)
    p.add_argument("--throughput-clips", type=int, default=1000)
    p.add_argument("--devices", default="cpu,vulkan", help="kpe's devices for the throughput")
    p.add_argument("--threads", type=int, default=2, help="CPU threads of kpe and PyTorch")
    p.add_argument("--quick", action="store_true", help="a few clips, no split check (CTest)")
    p.add_argument("--work", help="folder for the outputs (default: a temporary one)")
    p.add_argument("--markdown", help="also write the figures as markdown tables to this file")
    args = p.parse_args(argv)
    if not args.quick and not args.train:
        p.error("--train is required (no test file may be in it); --quick leaves the split unchecked")
    return args


def mm(sums):
    return 1000.0 * sums[0] / max(sums[1], 1)


def interpolation(clips, masks, outputs):
    """MPJPE (mm) over the masked frames and the share of the masked frames' KP cells equal to the truth's."""
    error = [0.0, 0]
    for n, out in enumerate(outputs):
        s, c = motion.mpjpe_sums(out, clips.clip(n), masks[n], clips.present)
        error = [error[0] + s, error[1] + c]
    kp = motion.kp_of(np.concatenate(outputs), clips.offsets, clips.skeleton)
    masked = np.concatenate(masks)
    cells = kp[masked][:, clips.available] == clips.kp[masked][:, clips.available]
    return {"mpjpe_mm": round(mm(error), 2), "kp_cells_equal": round(float(cells.mean()), 4)}


def reconstruction(clips, outputs):
    """MPJPE (mm) over every frame: world joints, and root-relative (the pose alone)."""
    figures = {}
    for key, relative in (("motion_mpjpe_mm", False), ("motion_mpjpe_root_relative_mm", True)):
        error = [0.0, 0]
        for n, out in enumerate(outputs):
            s, c = motion.mpjpe_sums(out, clips.clip(n), np.ones(len(out), bool), clips.present, relative)
            error = [error[0] + s, error[1] + c]
        figures[key] = round(mm(error), 2)
    return figures


def kp_accuracy(kp, clips):
    return round(float((kp[:, clips.available] == clips.kp[:, clips.available]).mean()), 4)


def majority(kp):
    """The majority class of each column of `kp` (the constant predictor the KP decoder must beat)."""
    counts = np.stack([(kp == v).sum(0) for v in (-1, 0, 1)])
    return np.array([-1, 0, 1], np.int8)[counts.argmax(0)]


def torch_command(args, corpus):
    """The PyTorch pipeline as its own process: (its JSON line, wall seconds)."""
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    argv = [sys.executable, os.path.join(HERE, "joint_space_torch.py"), corpus, "--model", args.model,
            "--threads", str(args.threads), "--mask-ratio", str(args.mask_ratio), "--seed", str(args.seed)]
    started = time.monotonic()
    done = subprocess.run(argv, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise inputs.InputProblem(f"joint_space_torch.py {corpus}: exit {done.returncode}: "
                                  f"{done.stderr.strip().splitlines()[-1] if done.stderr.strip() else ''}")
    return json.loads(done.stdout.strip().splitlines()[-1]), time.monotonic() - started


def repeated_corpus(path, clips_corpus, count):
    """`count` clips: the test clips over and over (names prefixed with the round)."""
    c = clips_corpus
    lengths = np.diff(c["offsets"])
    order = [n % len(lengths) for n in range(count)]
    joints = np.concatenate([c["joints"][c["offsets"][n]:c["offsets"][n + 1]] for n in order])
    offsets = np.concatenate(([0], np.cumsum(lengths[order]))).astype(np.int64)
    names = [f"r{i // len(lengths)}/{c['names'][n]}" for i, n in enumerate(order)]
    kpe.write_corpus(path, joints, offsets, names, skeleton=c["skeleton"], fps=30.0, up_axis=c["up_axis"],
                     units=c["units"], force=True)


def throughput(args, corpus, work, commands_present):
    big = os.path.join(work, "throughput.h5")
    repeated_corpus(big, corpus, args.throughput_clips)
    result = {"clips": args.throughput_clips, "load_average_before": round(os.getloadavg()[0], 2)}
    torch_line, torch_wall = torch_command(args, big)
    result["pytorch"] = {"clips_per_s": torch_line["clips_per_second"], "seconds": torch_line["seconds"],
                         "process_seconds": round(torch_wall, 2), "threads": torch_line["threads"]}
    for device in args.devices.split(","):
        if not commands_present:
            result[device] = None
            continue
        commands = Commands(args.kpe, args.model, work, device, args.threads)
        try:
            seconds = commands.run("interpolate", big, os.path.join(work, f"throughput_{device}.h5"),
                                   "--mask-ratio", str(args.mask_ratio), "--seed", str(args.seed))
        except inputs.InputProblem as problem:
            if device != "cpu" and "device" in str(problem).lower():
                result[device] = {"skipped": str(problem)}
                continue
            raise
        result[device] = {"clips_per_s": round(args.throughput_clips / seconds, 2), "seconds": round(seconds, 2),
                          "x_pytorch": round(torch_line["seconds"] / seconds, 2)}
    result["load_average_after"] = round(os.getloadavg()[0], 2)
    return result


def largest_difference(a, b):
    return max(float(np.abs(x - y).max()) for x, y in zip(a, b) if x is not None and y is not None)


def edit_masks(clips, edits):
    masks = [np.zeros(len(clips.clip(n)), bool) for n in range(len(clips))]
    for e in edits:
        masks[e.clip] = e.span(len(masks[e.clip]))
    return masks


def interpolation_figures(args, clips, networks, commands):
    masks = motion.random_masks(np.diff(clips.offsets), args.mask_ratio, args.seed)
    outputs = {
        "linear": [motion.fill_linear(clips.clip(n), masks[n]) for n in range(len(clips))],
        "nearest": [motion.fill_nearest(clips.clip(n), masks[n]) for n in range(len(clips))],
        "motion_vae_alone": run(networks, clips, "alone", masks),
        "pytorch_pipeline": run(networks, clips, "interpolate", masks),
    }
    if commands:
        outputs["kpe_interpolate"] = commands.interpolate(args.test, clips, masks)
    figures = {"mask_ratio": args.mask_ratio, "masked_frames": int(np.concatenate(masks).sum()),
               **{k: interpolation(clips, masks, v) for k, v in outputs.items()}}
    if commands:  # a KP class at the threshold may flip between the two: a figure, not a check
        figures["kpe_interpolate"]["max_difference_from_pytorch_m"] = largest_difference(
            outputs["kpe_interpolate"], outputs["pytorch_pipeline"])
    return figures


def reconstruction_figures(args, clips, networks, commands):
    torch_motion = run(networks, clips, "motion")
    rows = {"pytorch": {**reconstruction(clips, torch_motion),
                        "kp_accuracy": kp_accuracy(np.concatenate(run(networks, clips, "kp")), clips)},
            "majority_of_test_columns": {"kp_accuracy": kp_accuracy(
                np.broadcast_to(majority(clips.kp), clips.kp.shape), clips)}}
    train_kp = args.train_kp or (args.train and args.train[:-3] + "_kp.h5")
    if train_kp and os.path.exists(train_kp):
        with h5py.File(train_kp, "r") as f:
            rows["majority_of_train_columns"] = {"kp_accuracy": kp_accuracy(
                np.broadcast_to(majority(f["kp"][()]), clips.kp.shape), clips)}
    if commands:
        kpe_motion = commands.reconstruct_motion(args.test, clips)
        worst = largest_difference(kpe_motion, torch_motion)
        if worst > AGREEMENT_M:
            raise inputs.InputProblem(f"kpe reconstruct: {worst:.3g} m from the PyTorch reconstruction "
                                      f"(more than {AGREEMENT_M} m)")
        rows["kpe_reconstruct"] = {**reconstruction(clips, kpe_motion),
                                   "kp_accuracy": kp_accuracy(commands.reconstruct_kp(args.test, clips), clips),
                                   "max_difference_from_pytorch_m": worst}
    return rows


def modification_figures(args, clips, networks, commands):
    """The edits through PyTorch and kpe modify; beside them the same spans
    masked without an edit: how often the output holds the class by chance."""
    edits = edits_.choose(clips, args.edits, args.seed + 1)
    spans = edit_masks(clips, edits)
    subset = [e.clip for e in edits]
    outputs = {"pytorch": run(networks, clips, "interpolate", spans, {e.clip: [e.as_tuple()] for e in edits},
                              subset=subset),
               "span_masked_without_edit": run(networks, clips, "interpolate", spans, subset=subset)}
    if commands:
        outputs["kpe_modify"] = commands.modify(args.test, clips, edits)
    figures = {"edits": len(edits), "span_frames": list(edits_.SPAN_FRAMES), "example": edits[0].argument()}
    for k, v in outputs.items():
        held, outside, _ = edits_.score(edits, v, clips)
        figures[k] = {"held_share": round(held, 4), "mpjpe_outside_mm": round(outside, 2)}
    if commands:
        figures["kpe_modify"]["max_difference_from_pytorch_m"] = largest_difference(
            outputs["kpe_modify"], outputs["pytorch"])
    return figures


def measure(args, work):
    torch.set_num_threads(args.threads)
    for path in (args.train, args.test_kp, args.train_kp, args.dataset2):
        if path and not os.path.exists(path):
            raise inputs.InputProblem(f"{path}: no such file or folder")
    corpus = kpe.read_corpus(args.test)
    names = list(corpus["names"])
    if not args.quick:
        with h5py.File(args.train, "r") as f:
            train_names = [n.decode() if isinstance(n, bytes) else n for n in f["names"][()]]
        inputs.check_split(args.test, names, args.train, train_names, dataset2=args.dataset2)
    if not np.all(corpus["rates"] == 30.0):
        raise inputs.InputProblem(f"{args.test}: /fps: the measurements compare 30 fps frames one to one")
    clips = motion.Clips(corpus)
    if args.test_kp:
        inputs.check_kp(args.test_kp, args.test, names, clips.offsets, corpus["skeleton"], clips.kp)
    model = inputs.check_model(args.model, corpus["skeleton"])
    networks = Networks(args.model)
    commands = Commands(args.kpe, args.model, work, "cpu", args.threads)
    present = commands.available()
    figures = {"model": {**model, "path": args.model}, "clips": len(clips), "frames": int(clips.offsets[-1]),
               "seed": args.seed, "kpe_commands": present}

    figures["interpolation"] = interpolation_figures(args, clips, networks, commands if present else None)
    figures["reconstruction"] = reconstruction_figures(args, clips, networks, commands if present else None)
    figures["modification"] = modification_figures(args, clips, networks, commands if present else None)
    figures["throughput"] = throughput(args, corpus, work, present)
    return figures


def markdown(f):
    """The figures as the model card's tables (models/README.md#measurements)."""
    i, r, m, t = f["interpolation"], f["reconstruction"], f["modification"], f["throughput"]
    out = [f"Interpolation, {i['mask_ratio']:.0%} of the model frames of every test clip masked at random (seed "
           f"{f['seed']}; {i['masked_frames']:,} of {f['frames']:,} frames at 30 fps):", "",
           "| method | MPJPE over the masked frames (mm) | KP cells of the masked frames equal to the truth's |",
           "|---|---|---|"]
    out += [f"| {k} | {v['mpjpe_mm']:.2f} | {v['kp_cells_equal']:.4f} |" for k, v in i.items() if isinstance(v, dict)]
    out += ["", "Reconstruction (every frame):", "",
            "| through | motion MPJPE (mm) | root-relative (mm) | KP class accuracy |", "|---|---|---|---|"]
    for k, v in r.items():
        out.append(f"| {k} | {v.get('motion_mpjpe_mm', '')} | {v.get('motion_mpjpe_root_relative_mm', '')} | "
                   f"{v['kp_accuracy']:.4f} |")
    out += ["", f"Modification, {m['edits']} edits (one phrase, one sign, {m['span_frames'][0]}-{m['span_frames'][1]} "
            f"frames, e.g. `{m['example']}`):", "",
            "| output | edited class held >= 5 frames in the span | MPJPE outside the span (mm) |", "|---|---|---|"]
    out += [f"| {k} | {v['held_share']:.4f} | {v['mpjpe_outside_mm']:.2f} |" for k, v in m.items()
            if isinstance(v, dict)]
    out += ["", f"Throughput, interpolation of {t['clips']:,} clips (load average {t['load_average_before']:.1f} "
            f"before, {t['load_average_after']:.1f} after):", "", "| pipeline | clips/s | x PyTorch |", "|---|---|---|"]
    for k in [k for k in t if isinstance(t[k], dict)]:
        v = t[k]
        out.append(f"| {k} | {v.get('skipped', v.get('clips_per_s'))} | {v.get('x_pytorch', 1.0)} |")
    return "\n".join(out)


def main(argv=None):
    args = parse(argv)
    if args.quick and not (os.path.exists(args.test) and os.path.exists(args.model)):
        print(f"joint_space_measurements.py: skipped: {args.test} or {args.model} is absent", file=sys.stderr)
        return 77
    try:
        if args.work:
            os.makedirs(args.work, exist_ok=True)
            figures = measure(args, args.work)
        else:
            with tempfile.TemporaryDirectory(prefix="joint_space_measurements.") as work:
                figures = measure(args, work)
    except (inputs.InputProblem, kpe.Error, ValueError, OSError) as problem:
        print(f"joint_space_measurements.py: {problem}", file=sys.stderr)
        return 1
    m = figures["model"]
    print(f"joint space on {figures['clips']} clips; model {m['path']} (d {m['d_model']}, {m['num_layers']} layers, "
          f"{m['steps']} steps); kpe's joint-space commands: {'present' if figures['kpe_commands'] else 'absent'}")
    print(markdown(figures))
    print(json.dumps(figures))
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(figures) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
