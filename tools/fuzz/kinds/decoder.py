"""Decoder weights and latents (`kpe decode --weights W --latents L`): the
reference fixtures of tests/data/decode hold both (/decoder and /z,
/lengths, /names, /y), so each is a seed of either kind."""

import os
import shutil

import h5py
import numpy as np

from fuzz import h5edit, text
from fuzz.kinds import DECODE_FIXTURES, Invalid, Kind, corpus_must_extract

# Small ones: a motion decoder, a class-conditional one, a HumanML3D one (--to-corpus).
FIXTURES = ("d32_h1_l1_relu_post.h5", "d128_h4_l2_relu_pre_classes.h5", "d256_h4_l1_ff1024_gelu_post_hml3d.h5")
INTEGER_ATTRIBUTES = ("d_model", "nhead", "num_layers", "dim_feedforward", "output_dim", "norm_first")
STRING_ATTRIBUTES = ("architecture", "activation", "output")


def fixture_seeds(folder):
    seeds = []
    for name in FIXTURES:
        source = os.path.join(DECODE_FIXTURES, name)
        if os.path.exists(source):
            seeds.append(os.path.join(folder, name))
            shutil.copyfile(source, seeds[-1])
    return seeds


def decode(kpe, weights, latents, out_dir, to_corpus):
    cmd = [kpe, "decode", "--weights", weights, "--latents", latents, "-o", os.path.join(out_dir, "out.h5"),
           "--device", "cpu", "--threads", "1", "-q"]
    return cmd + ["--to-corpus"] if to_corpus else cmd


def hml3d(seed):
    return "hml3d" in os.path.basename(seed)


class DecodeKind(Kind):
    """Weights or latents: the fixtures are seeds of both; the other file of a run is the seed itself."""
    ext = ".h5"

    def seeds(self, kpe, folder):
        return fixture_seeds(folder)

    def check_accepted(self, kpe, run, out_dir, rerun):
        if "--to-corpus" in run.cmd:
            corpus_must_extract(kpe, run, out_dir, rerun)


class Weights(DecodeKind):
    name = "decoder"

    def commands(self, kpe, path, out_dir, seed):
        return [decode(kpe, path, seed, out_dir, hml3d(seed))]

    def tensor(self, rng, path):
        with h5py.File(path, "r") as f:
            return "decoder/" + rng.choice(sorted(f["decoder"].keys()))

    # ---- structure ----

    def gen_attributes(self, rng, path, seed):
        h5edit.copy(seed, path)
        how = rng.choice(("integer", "integer", "eps", "string", "unknown"))
        if how == "integer":
            name, value = rng.choice(INTEGER_ATTRIBUTES), rng.choice(h5edit.ABSURD_INTEGERS + h5edit.ABSURD_NUMBERS)
        elif how == "eps":
            name, value = "layer_norm_eps", rng.choice(h5edit.ABSURD_NUMBERS)
        elif how == "string":
            name, value = rng.choice(STRING_ATTRIBUTES), text.hostile_string(rng)
        else:
            name, value = text.hostile_string(rng).decode("utf-8", "replace") or "x", 1
        h5edit.set_attribute(path, "decoder", name, value)
        return "attribute %r = %r" % (name, value)

    def gen_huge_tensor(self, rng, path, seed):
        """A tensor whose dataset declares ~1e9 elements or more (never written)."""
        return self.edited_copy(seed, path, h5edit.declare_huge, self.tensor(rng, seed), rng)

    def gen_gzip_bomb(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.gzip_bomb, self.tensor(rng, seed), rng)

    def gen_tensor_shape(self, rng, path, seed):
        h5edit.copy(seed, path)
        name = self.tensor(rng, path)
        with h5py.File(path, "r+") as f:
            values = f[name][()]
            how = rng.choice(("transposed", "flat", "extra-dim", "empty", "nan", "strings", "scalar"))
            if how == "transposed":
                values = values.T if values.ndim > 1 else values[:, None]
            elif how == "flat":
                values = values.reshape(-1)
            elif how == "extra-dim":
                values = values[None]
            elif how == "empty":
                values = values[:0]
            elif how == "nan":
                values = values.copy()
                values.flat[0] = np.nan
            elif how == "strings":
                values = h5edit.string_array(["x"] * 3)
            else:
                values = np.float32(1.0)
            h5edit.replace(f, name, values)
        return "%s %s" % (name, how)


class Latents(DecodeKind):
    name = "latents"

    def commands(self, kpe, path, out_dir, seed):
        return [decode(kpe, seed, path, out_dir, hml3d(seed))]

    # ---- structure ----

    def gen_huge_extent(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.declare_huge, rng.choice(("z", "lengths", "names")), rng)

    def gen_gzip_bomb(self, rng, path, seed):
        return self.edited_copy(seed, path, h5edit.gzip_bomb, "z", rng)

    def gen_lengths(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            lengths = f["lengths"][()].astype(np.int64)
            value = rng.choice(h5edit.ABSURD_INTEGERS + (65000, 65001, 100000))
            lengths[rng.randrange(len(lengths))] = value
            h5edit.replace(f, "lengths", lengths)
        return "lengths %s" % lengths.tolist()

    def gen_z(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            z = f["z"][()]
            how = rng.choice(("nan", "inf", "huge", "rows", "columns", "1d", "int"))
            if how in ("nan", "inf", "huge"):
                z.flat[rng.randrange(z.size)] = {"nan": np.nan, "inf": np.inf, "huge": 3e38}[how]
            elif how == "rows":
                z = np.concatenate([z, z])
            elif how == "columns":
                z = z[:, :-1]
            elif how == "1d":
                z = z.reshape(-1)
            else:
                z = z.astype(np.int64)
            h5edit.replace(f, "z", z)
        return "z %s" % how

    def gen_names(self, rng, path, seed):
        """Names with NUL, escapes, invalid UTF-8; duplicates (refused with --to-corpus); too few."""
        h5edit.copy(seed, path)
        how = h5edit.damage_names(path, rng)
        return Invalid(how) if " duplicate" in how and hml3d(seed) else how

    def gen_labels(self, rng, path, seed):
        h5edit.copy(seed, path)
        with h5py.File(path, "r+") as f:
            n = len(f["lengths"])
            value = rng.choice(h5edit.ABSURD_INTEGERS)
            h5edit.replace(f, "y", np.array([value] * n, dtype=np.int64))
        return "y %d" % value
