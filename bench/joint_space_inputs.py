"""The inputs of bench/joint_space_measurements.py, checked before anything is
measured: the test corpus holds exactly the test split (the Bandai-Namco
dataset-2 files whose trailing number is a multiple of 10, 262 of them, none of
them in the training corpus), its KP file is `kpe extract`'s of it, and the
model file has the four networks and the representation's attributes
(docs/file-layouts.md#joint-space-model). A failed check is one line naming the
file, the item and the problem (InputProblem)."""
import os
import re

import h5py
import numpy as np

TEST_FILES = 262
SPLIT_NAME = re.compile(r"^dataset-2/(.+?)_(\d+)$")  # tools/prepare_joint_space_data.sh's names
NETWORKS = {"motion_encoder": ("temos", "input_dim", 51), "kp_encoder": ("temos", "input_dim", 392),
            "motion_decoder": ("actor", "output_dim", 51), "kp_decoder": ("actor", "output_dim", 392)}
ROOT_ATTRIBUTES = {"model": "kpe joint space", "feature_dim": 51, "kp_dim": 392, "fps": 15.0, "frame_step": 2,
                   "canonical_facing": "hips", "kp_profile": "paper", "memory_order": "z_m z_p"}
NETWORK_ATTRIBUTES = ("d_model", "nhead", "num_layers", "dim_feedforward", "activation", "norm_first",
                      "layer_norm_eps")


class InputProblem(Exception):
    pass


def in_test_split(name):
    match = SPLIT_NAME.match(name)
    return bool(match) and int(match.group(2)) % 10 == 0


def check_split(test_path, test_names, train_path, train_names, expected=TEST_FILES, dataset2=None):
    """Every test name a dataset-2 file numbered a multiple of 10, once; as
    many as the split has (or, with the dataset-2 data folder, exactly its
    files so numbered); no training name in the test split nor in the test corpus."""
    outside = [n for n in test_names if not in_test_split(n)]
    if outside:
        raise InputProblem(f"{test_path}: /names: '{outside[0]}' is not a test-split file "
                           f"(dataset-2, trailing number a multiple of 10)")
    if len(set(test_names)) != len(test_names):
        raise InputProblem(f"{test_path}: /names: a name appears twice")
    if dataset2 is not None:
        files = sorted(os.path.splitext(f)[0] for f in os.listdir(dataset2) if f.endswith(".bvh"))
        wanted = {f"dataset-2/{f}" for f in files if in_test_split(f"dataset-2/{f}")}
        missing = sorted(wanted - set(test_names))
        if missing or len(wanted) != len(test_names):
            raise InputProblem(f"{test_path}: /names: {len(test_names)} names, {dataset2} has {len(wanted)} test-split "
                               f"files" + (f" ('{missing[0]}' is missing)" if missing else ""))
    elif len(test_names) != expected:
        raise InputProblem(f"{test_path}: /names: {len(test_names)} sequences, the test split has {expected}")
    if train_names is not None:
        leaked = [n for n in train_names if in_test_split(n)]
        if leaked:
            raise InputProblem(f"{train_path}: /names: '{leaked[0]}' is a test-split file")
        shared = sorted(set(train_names) & set(test_names))
        if shared:
            raise InputProblem(f"{train_path}: /names: '{shared[0]}' is also in {test_path}")


def check_kp(kp_path, corpus_path, names, offsets, skeleton, extracted):
    """The KP file is `kpe extract`'s of the corpus: its names, its frames,
    the paper's profile and, cell for cell, the KP extracted here."""
    with h5py.File(kp_path, "r") as f:
        for item in ("kp", "offsets", "names"):
            if item not in f:
                raise InputProblem(f"{kp_path}: /{item}: missing")
        kp_names = [n.decode() if isinstance(n, bytes) else n for n in f["names"][()]]
        if kp_names != list(names):
            raise InputProblem(f"{kp_path}: /names: not the names of {corpus_path}")
        if not np.array_equal(f["offsets"][()], offsets):
            raise InputProblem(f"{kp_path}: /offsets: not the 30 fps frames of {corpus_path}")
        if f.attrs.get("profile") != "paper" or f.attrs.get("skeleton") != skeleton:
            raise InputProblem(f"{kp_path}: attributes profile, skeleton: {f.attrs.get('profile')}, "
                               f"{f.attrs.get('skeleton')}; the measurements need paper, {skeleton}")
        kp = f["kp"][()]
    if kp.shape != extracted.shape or not np.array_equal(kp, extracted):
        cells = int((kp != extracted).sum()) if kp.shape == extracted.shape else "all"
        raise InputProblem(f"{kp_path}: /kp: {cells} cells differ from the KP kpe extracts from {corpus_path}")
    return kp


def check_model(path, skeleton):
    """The four networks (architecture, sizes, the same transformer shape),
    /mean and /std [51], the root attributes, and the corpus's skeleton."""
    if not os.path.isfile(path):
        raise InputProblem(f"{path}: no such model file")
    with h5py.File(path, "r") as f:
        shape = None
        for group, (architecture, dim_name, dim) in NETWORKS.items():
            if group not in f:
                raise InputProblem(f"{path}: /{group}: missing (a joint-space model has the four networks)")
            a = f[group].attrs
            if a.get("architecture") != architecture or a.get(dim_name) != dim:
                raise InputProblem(f"{path}: /{group}: architecture {a.get('architecture')}, {dim_name} "
                                   f"{a.get(dim_name)}; expected {architecture}, {dim}")
            this = tuple(a.get(k) for k in NETWORK_ATTRIBUTES)
            if shape is not None and this != shape:
                raise InputProblem(f"{path}: /{group}: its transformer shape differs from /motion_encoder's")
            shape = this
        for item in ("mean", "std"):
            if item not in f or f[item].shape != (51,):
                raise InputProblem(f"{path}: /{item}: missing or not [51]")
        for key, value in ROOT_ATTRIBUTES.items():
            if f.attrs.get(key) != value:
                raise InputProblem(f"{path}: attribute {key}: {f.attrs.get(key)!r}, expected {value!r}")
        if f.attrs.get("skeleton") != skeleton:
            raise InputProblem(f"{path}: attribute skeleton: {f.attrs.get('skeleton')!r}, the corpus's is {skeleton!r}")
        return {"d_model": int(shape[0]), "nhead": int(shape[1]), "num_layers": int(shape[2]),
                "dim_feedforward": int(shape[3]), "steps": int(f.attrs.get("steps", -1))}
