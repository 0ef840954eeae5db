"""export_model.py --check: the module's own forward pass (reference_runs.py)
against `kpe encode` / `kpe decode --device cpu` on the file just written,
on random inputs of mixed lengths. The module runs in float64 on its own
float32 weights, so the difference is kpe's alone."""

import copy
import os
import re
import subprocess
import tempfile

from checkpoint_reader import shown
from reference_runs import part_module, run_decoder, run_encoder

TOLERANCE = 1e-4
LENGTHS = (1, 2, 9, 40, 97)


class CheckError(Exception):
    """kpe cannot be run, or disagrees with the module: one line."""


def run_kpe(kpe, command, arguments):
    try:
        done = subprocess.run([kpe, command, *arguments, "--device", "cpu"], capture_output=True, text=True)
    except OSError as e:
        raise CheckError(f"cannot run {shown(kpe)} ({e.strerror}); give the kpe binary with --kpe PATH") from None
    if done.returncode != 0:
        if not has_command(kpe, command):
            raise CheckError(f"{shown(kpe)} has no `kpe {command}` command (an older kpe?); give one with --kpe PATH")
        lines = (done.stderr or done.stdout).strip().splitlines()
        raise CheckError(f"kpe {command} failed: {shown(lines[0] if lines else f'exit status {done.returncode}')}")


def has_command(kpe, command):
    """Whether `kpe COMMAND --help` is that command's help (an older kpe prints its own, without it)."""
    done = subprocess.run([kpe, command, "--help"], capture_output=True, text=True)
    return done.returncode == 0 and re.search(rf"^Usage: \S+ {command}\b", done.stdout, re.MULTILINE) is not None


def table_rows(tensors, name, default=5000):
    return tensors[name].shape[0] if name in tensors else default


def compare_with_kpe(model, source, weights, groups, kpe):
    """(largest difference, where) of kpe's outputs from `weights` and
    `model`'s; CheckError unless within TOLERANCE."""
    import h5py
    import numpy as np
    import torch
    generator = torch.Generator().manual_seed(0)
    worst = (0.0, "")
    with tempfile.TemporaryDirectory() as tmp:
        if "encoder" in groups:
            tensors, attrs = groups["encoder"]
            tokens = 2 if "logvar_token" in tensors or attrs["architecture"] == "mld" else 1
            longest = table_rows(tensors, "query_pos_encoder.pe") - tokens
            lengths = [min(n, longest) for n in LENGTHS]
            offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
            x = torch.randn(int(offsets[-1]), attrs["input_dim"], generator=generator).float().numpy()
            labels = None
            if attrs["architecture"] == "actor":
                labels = torch.randint(0, tensors["mu_token"].shape[0], (len(lengths),), generator=generator).numpy()
            features, encoded = os.path.join(tmp, "features.h5"), os.path.join(tmp, "encoded.h5")
            with h5py.File(features, "w") as f:
                f["x"], f["offsets"] = x, offsets
                if labels is not None:
                    f["labels"] = labels.astype(np.int64)
            run_kpe(kpe, "encode", ["--weights", weights, "--features", features, "-o", encoded])
            module = copy.deepcopy(part_module(model, source, "encoder")).double().eval()
            mu, logvar = run_encoder(module, source, x, offsets, labels)
            with h5py.File(encoded, "r") as f:
                worst = max(worst, (difference(f, "mu", mu), "encoder mu"))
                if logvar is not None:
                    worst = max(worst, (difference(f, "logvar", logvar), "encoder logvar"))
        if "decoder" in groups:
            tensors, attrs = groups["decoder"]
            longest = table_rows(tensors, "query_pos_decoder.pe")
            lengths = [min(n, longest) for n in LENGTHS]
            z = torch.randn(len(lengths), attrs["d_model"], generator=generator).float()
            y = None
            if "actionBiases" in tensors:
                y = torch.randint(0, tensors["actionBiases"].shape[0], (len(lengths),), generator=generator).numpy()
            latents, decoded = os.path.join(tmp, "latents.h5"), os.path.join(tmp, "decoded.h5")
            with h5py.File(latents, "w") as f:
                f["z"], f["lengths"] = z.numpy(), np.array(lengths, dtype=np.int64)
                if y is not None:
                    f["y"] = y.astype(np.int64)
            run_kpe(kpe, "decode", ["--weights", weights, "--latents", latents, "-o", decoded])
            module = copy.deepcopy(part_module(model, source, "decoder")).double().eval()
            expected = run_decoder(module, source, z.double(), lengths, y)
            with h5py.File(decoded, "r") as f:
                worst = max(worst, (difference(f, "out", expected), "decoder output"))
    if not worst[0] <= TOLERANCE:
        raise CheckError(f"kpe on the CPU differs from the module by up to {worst[0]:.3g} ({worst[1]}), "
                         f"more than {TOLERANCE:g}")
    return worst


def difference(h5file, name, expected):
    """The largest absolute difference of kpe's dataset `name` from `expected` (inf where not finite)."""
    import numpy as np
    expected = expected.detach().numpy() if hasattr(expected, "detach") else np.asarray(expected)
    if name not in h5file or h5file[name].shape != expected.shape:
        raise CheckError(f"kpe's output has no /{name} of shape {list(expected.shape)}")
    gap = np.abs(h5file[name][()].astype(np.float64) - expected)
    return float(gap.max()) if np.isfinite(gap).all() else float("inf")
