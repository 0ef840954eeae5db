"""The `kpe` side of bench/joint_space_measurements.py: `kpe reconstruct`,
`kpe interpolate` and `kpe modify` run as commands on a corpus (docs/commands.md),
their outputs read back and checked against the input (names, frames; known
frames of interpolate exactly the input's)."""
import os
import subprocess
import time

import h5py
import numpy as np

import kpe
from joint_space_inputs import InputProblem


class Commands:
    def __init__(self, binary, model, work, device="cpu", threads=0):
        self.binary, self.model, self.work = binary, model, work
        self.device, self.threads = device, threads

    def available(self):
        """Whether this kpe has the joint-space commands (the branch that adds them may not be merged yet)."""
        for command in ("reconstruct", "interpolate", "modify"):
            done = subprocess.run([self.binary, command, "--help"], capture_output=True, text=True)
            if done.returncode != 0 or "--model" not in done.stdout:  # an unknown command gets kpe's own help
                return False
        return True

    def run(self, command, corpus, output, *options):
        """Runs `kpe COMMAND CORPUS -o OUTPUT --model M ...`; its wall-clock seconds."""
        argv = [self.binary, command, corpus, "-o", output, "--model", self.model, "--device", self.device,
                "--force", "--quiet", *options]
        if self.threads:
            argv += ["--threads", str(self.threads)]
        env = dict(os.environ, LP_NUM_THREADS=os.environ.get("LP_NUM_THREADS", "2"))
        started = time.monotonic()
        done = subprocess.run(argv, capture_output=True, text=True, env=env)
        seconds = time.monotonic() - started
        if done.returncode != 0:
            raise InputProblem(f"{self.binary} {command}: exit {done.returncode}: "
                               f"{done.stderr.strip().splitlines()[-1] if done.stderr.strip() else '(no message)'}")
        return seconds

    def motion(self, path, clips):
        """The joints [T, 17, 3] per clip of an output corpus, checked to have the input's names and frames."""
        out = kpe.read_corpus(path)
        if list(out["names"]) != clips.names or not np.array_equal(out["offsets"], clips.offsets):
            raise InputProblem(f"{path}: /names, /offsets: not the input's sequences and frames")
        if out["skeleton"] != "kp17" or not np.isfinite(out["joints"]).all():
            raise InputProblem(f"{path}: /joints: skeleton {out['skeleton']}, or values that are not finite")
        return [out["joints"][out["offsets"][n]:out["offsets"][n + 1]] for n in range(len(clips))]

    def interpolate(self, corpus, clips, masks):
        """Output joints per clip, `masks` given as a mask file (/mask over the corpus's frames, /names)."""
        mask_path = os.path.join(self.work, "mask.h5")
        with h5py.File(mask_path, "w") as f:
            f.create_dataset("mask", data=np.concatenate(masks).astype(np.uint8))
            f.create_dataset("names", data=np.array(clips.names, dtype=object), dtype=h5py.string_dtype())
        output = os.path.join(self.work, f"interpolated_{self.device}.h5")
        self.run("interpolate", corpus, output, "--mask", mask_path)
        outputs = self.motion(output, clips)
        for n, (out, masked) in enumerate(zip(outputs, masks)):
            if not np.array_equal(out[~masked], clips.clip(n)[~masked]):
                raise InputProblem(f"{output}: sequence '{clips.names[n]}': known frames differ from the input "
                                   f"(at most {np.abs(out[~masked] - clips.clip(n)[~masked]).max():.3g} m)")
        return outputs

    def reconstruct_motion(self, corpus, clips):
        output = os.path.join(self.work, f"reconstructed_{self.device}.h5")
        self.run("reconstruct", corpus, output)
        return self.motion(output, clips)

    def reconstruct_kp(self, corpus, clips):
        """KP int8 [F, 392] (30 fps) of `kpe reconstruct --kp`."""
        output = os.path.join(self.work, f"reconstructed_kp_{self.device}.h5")
        self.run("reconstruct", corpus, output, "--kp")
        with h5py.File(output, "r") as f:
            kp, offsets = f["kp"][()], f["offsets"][()]
        if not np.array_equal(offsets, clips.offsets) or kp.shape != clips.kp.shape:
            raise InputProblem(f"{output}: /kp, /offsets: not the input's 30 fps frames")
        return kp

    def modify(self, corpus, clips, edits):
        output = os.path.join(self.work, f"modified_{self.device}.h5")
        options = []
        for e in edits:
            options += ["--edit", e.argument()]
        self.run("modify", corpus, output, *options)
        return self.motion(output, clips)
