"""`kpe export` end to end: BVH back through `kpe import` and through an independent NumPy
BVH reader written here (Holden-style forward kinematics: parse the hierarchy, compose each
joint's channel rotations in file order, world = parent world * local), npy and json
round trips, per-sequence rates, and hostile input (NaN, names that leave the folder,
existing outputs, zero-length bones, one-frame sequences, skeletons without a tree).

Environment: KPE_BINARY (the kpe command), KPE_SHARED_DIR (../shared; the checks on the
recorded samples skip without it).
"""
import json
import os
import pathlib
import subprocess

import h5py
import numpy as np
import pytest

KPE = os.environ.get("KPE_BINARY", "kpe")
SHARED = pathlib.Path(os.environ.get("KPE_SHARED_DIR", pathlib.Path(__file__).parents[3] / ".." / "shared"))
SAMPLES = SHARED / "motion-samples"

KP17_PARENTS = [-1, 0, 0, 1, 2, 3, 4, 0, 7, 7, 7, 8, 9, 11, 12, 10, 10]
SMPL22_PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
SMPL_KP = [0, 1, 2, 4, 5, 10, 11, 12, 16, 17, 15, 18, 19, 20, 21]  # KP joints of humanml3d/smpl, skeleton.cpp
SKELETONS = {"kp17": (KP17_PARENTS, list(range(17))), "kp15": (KP17_PARENTS[:15], list(range(15))),
             "humanml3d": (SMPL22_PARENTS, SMPL_KP)}


def kpe(*args, ok=True):
    done = subprocess.run([KPE, *map(str, args)], capture_output=True, text=True)
    if ok:
        assert done.returncode == 0, done.stderr
    return done


def write_corpus(path, sequences, skeleton, fps=30.0, up_axis="z", units="m", rates=None):
    """sequences: {name: [T, J, 3]}."""
    names = list(sequences)
    frames = [np.asarray(sequences[n], np.float32) for n in names]
    with h5py.File(path, "w") as f:
        f["joints"] = np.concatenate(frames)
        f["offsets"] = np.cumsum([0] + [len(x) for x in frames]).astype(np.int64)
        f.create_dataset("names", data=names, dtype=h5py.string_dtype())
        if rates is not None:
            f["fps"] = np.asarray(rates, np.float64)
        f.attrs.update({"skeleton": skeleton, "fps": fps, "up_axis": up_axis, "units": units})


def read_corpus(path):
    with h5py.File(path, "r") as f:
        joints, offsets = f["joints"][:].astype(np.float64), f["offsets"][:]
        names = [n.decode() if isinstance(n, bytes) else n for n in f["names"][:]]
        attrs = dict(f.attrs)
        rates = f["fps"][:] if "fps" in f else None
    return {n: joints[offsets[i]:offsets[i + 1]] for i, n in enumerate(names)}, attrs, rates


def metres_z_up(x, up_axis, units):
    x = np.asarray(x, np.float64) * {"m": 1.0, "cm": 0.01}[units]
    return np.stack([x[..., 0], -x[..., 2], x[..., 1]], -1) if up_axis == "y" else x


def mean_length_projection(x, parents):
    """Each bone at its mean length over the sequence, in its own direction per frame."""
    p = np.zeros_like(x)
    p[:, 0] = x[:, 0]
    for j in range(1, len(parents)):
        d = x[:, j] - x[:, parents[j]]
        length = np.linalg.norm(d, axis=-1)
        p[:, j] = p[:, parents[j]] + length.mean() * d / np.maximum(length, 1e-12)[:, None]
    return p


def constant_length_motion(parents, frames, seed):
    """Bones of fixed lengths (5 to 40 cm) in smoothly wandering directions, metres, z up
    (no standing body: imports of it pass --no-sanity)."""
    rng = np.random.default_rng(seed)
    J = len(parents)
    lengths = rng.uniform(0.05, 0.4, J)
    phase, speed = rng.uniform(0, 2 * np.pi, (J, 3)), rng.uniform(0.05, 0.25, (J, 3))
    t = np.arange(frames)[:, None]
    x = np.zeros((frames, J, 3))
    x[:, 0] = np.concatenate([0.1 * np.sin(0.03 * t), 0.02 * t, 0.9 + 0.05 * np.sin(0.2 * t)], -1)
    for j in range(1, J):
        d = np.sin(speed[j] * t + phase[j]) + np.array([0, 0, 1.0])
        x[:, j] = x[:, parents[j]] + lengths[j] * d / np.linalg.norm(d, axis=-1, keepdims=True)
    return x


# --- an independent BVH reader -------------------------------------------------------------

def read_bvh(path):
    """(names, parents, positions [T, joints, 3], fps) of every joint (End Sites left out)."""
    tokens = pathlib.Path(path).read_text().split()
    assert tokens[0] == "HIERARCHY"
    names, parents, offsets, channels, stack, i = [], [], [], [], [], 1
    while tokens[i] != "MOTION":
        tok = tokens[i]
        if tok in ("ROOT", "JOINT"):
            names.append(tokens[i + 1])
            parents.append(stack[-1] if stack else -1)
            i += 2
        elif tok == "End":
            names.append(None)
            parents.append(stack[-1])
            i += 2
        elif tok == "{":
            stack.append(len(names) - 1)
            i += 1
        elif tok == "}":
            stack.pop()
            i += 1
        elif tok == "OFFSET":
            offsets.append([float(v) for v in tokens[i + 1:i + 4]])
            channels.append([])
            i += 4
        elif tok == "CHANNELS":
            n = int(tokens[i + 1])
            channels[-1] = tokens[i + 2:i + 2 + n]
            i += 2 + n
        else:
            raise ValueError(f"unexpected token {tok!r}")
    frames = int(tokens[i + 2])
    frame_time = float(tokens[i + 5])
    values = np.array(tokens[i + 6:], np.float64).reshape(frames, -1)

    def axis_rotation(axis, degrees):
        """Right-handed rotations about x, y, z for column vectors, one per frame."""
        a = np.radians(degrees)
        c, s, o, z = np.cos(a), np.sin(a), np.ones_like(a), np.zeros_like(a)
        rows = {"X": [[o, z, z], [z, c, -s], [z, s, c]],
                "Y": [[c, z, s], [z, o, z], [-s, z, c]],
                "Z": [[c, -s, z], [s, c, z], [z, z, o]]}[axis]
        return np.moveaxis(np.array(rows), -1, 0)

    world_r, world_p, column = [], [], 0
    for j, name in enumerate(names):
        translation = np.tile(offsets[j], (frames, 1))
        rotation = np.tile(np.eye(3), (frames, 1, 1))
        for ch in channels[j]:
            v = values[:, column]
            column += 1
            if ch.endswith("position"):
                translation[:, "XYZ".index(ch[0])] = v
            else:
                rotation = rotation @ axis_rotation(ch[0], v)
        if parents[j] < 0:
            world_r.append(rotation)
            world_p.append(translation)
        else:
            pr, pp = world_r[parents[j]], world_p[parents[j]]
            world_r.append(pr @ rotation)
            world_p.append(pp + np.einsum("tij,tj->ti", pr, translation))
    keep = [j for j, n in enumerate(names) if n is not None]
    positions = np.stack([world_p[j] for j in keep], 1)
    return [names[j] for j in keep], [parents[j] for j in keep], positions, 1.0 / frame_time


def test_the_reader_agrees_with_a_hand_computed_chain(tmp_path):
    (tmp_path / "chain.bvh").write_text(
        "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
        "Yrotation\n JOINT b\n {\n  OFFSET 1 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n"
        "   OFFSET 0 0 1\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 90 0 0 0 0 90\n")
    names, parents, p, fps = read_bvh(tmp_path / "chain.bvh")
    # Root at (1,2,3) turned 90 degrees about z: b's offset (1,0,0) goes to (0,1,0).
    assert names == ["a", "b"] and parents == [-1, 0] and fps == 2.0
    np.testing.assert_allclose(p[0], [[1, 2, 3], [1, 3, 3]], atol=1e-12)


# --- BVH round trips ---------------------------------------------------------------------------

def exported_positions(folder, name, tree_names):
    names, _, p, fps = read_bvh(folder / f"{name}.bvh")
    return p[:, [names.index(n) for n in tree_names]], fps


KP17_NAMES = ["pelvis", "left_hip", "right_hip", "left_knee", "right_knee", "left_foot", "right_foot", "neck",
              "left_shoulder", "right_shoulder", "head", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
              "left_eye", "right_eye"]


@pytest.mark.parametrize("rest", ["first-frame", "tpose"])
@pytest.mark.parametrize("up,units", [("y", "cm"), ("z", "m")])
def test_constant_bone_lengths_come_back_within_a_millimetre(tmp_path, rest, up, units):
    seqs = {"walk": constant_length_motion(KP17_PARENTS, 90, 1), "set-2/run": constant_length_motion(KP17_PARENTS, 40, 2)}
    write_corpus(tmp_path / "c.h5", seqs, "kp17", rates=[30.0, 60.0])
    out = tmp_path / "bvh"
    kpe("export", tmp_path / "c.h5", "-o", out, "--skeleton-from", rest, "--up-axis", up, "--units", units, "-q")
    assert (out / "set-2" / "run.bvh").is_file()
    kpe("import", out, "-o", tmp_path / "back.h5", "--up-axis", up, "--units", units, "--no-sanity", "-q")
    back, attrs, rates = read_corpus(tmp_path / "back.h5")
    assert attrs["skeleton"] == "kp17" and sorted(back) == ["set-2/run", "walk"]
    for name, x in seqs.items():
        err = np.linalg.norm(back[name] - x, axis=-1)
        assert err.max() < 1e-3, (name, err.max())
        # The independent reader: the source's joints, and kpe import's.
        p, fps = exported_positions(out, name, KP17_NAMES)
        assert fps == pytest.approx(60.0 if name == "set-2/run" else 30.0, rel=1e-6)
        np.testing.assert_allclose(metres_z_up(p, up, units), x, atol=1e-3)
        np.testing.assert_allclose(metres_z_up(p, up, units), back[name], atol=2e-5)


def test_humanml3d_joints_of_constant_lengths_keep_every_joint(tmp_path):
    x = constant_length_motion(SMPL22_PARENTS, 60, 3)
    # Stored as HumanML3D ships them: y up, metres, 20 fps.
    y_up = np.stack([x[..., 0], x[..., 2], -x[..., 1]], -1)
    write_corpus(tmp_path / "h.h5", {"000001": y_up}, "humanml3d", fps=20.0, up_axis="y")
    kpe("export", tmp_path / "h.h5", "-o", tmp_path / "out", "-q")
    names, parents, p, fps = read_bvh(tmp_path / "out" / "000001.bvh")
    assert fps == 20.0 and names[0] == "pelvis" and "pelvis_to_spine1" in names
    smpl = ["pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle",
            "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar", "right_collar", "head",
            "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist"]
    np.testing.assert_allclose(p[:, [names.index(n) for n in smpl]] / 100, y_up, atol=1e-3)
    kpe("import", tmp_path / "out", "-o", tmp_path / "back.h5", "--units", "cm", "--no-sanity", "-q")
    back, attrs, _ = read_corpus(tmp_path / "back.h5")
    assert attrs["skeleton"] == "kp15"  # HumanML3D has no eyes
    np.testing.assert_allclose(back["000001"], x[:, SMPL_KP], atol=1e-3)


SAMPLE_SETS = [("bvh/cmu", 5.0), ("bvh/bandai-namco", 7.0), ("humanml3d", 0.01)]


@pytest.mark.skipif(not SAMPLES.is_dir(), reason="no ../shared/motion-samples")
@pytest.mark.parametrize("folder,mean_mm_at_most", SAMPLE_SETS)
def test_shared_samples_round_trip(tmp_path, folder, mean_mm_at_most):
    """Every frame within 1 mm of the source with each bone at its mean length (what the
    export promises), and of the source itself where the lengths are constant; the error
    against the source where they vary is printed (docs/export.md states it) and bounded."""
    kpe("import", SAMPLES / folder, "-o", tmp_path / "src.h5", "-q")
    source, attrs, _ = read_corpus(tmp_path / "src.h5")
    parents, kp = SKELETONS[attrs["skeleton"]]
    kpe("export", tmp_path / "src.h5", "-o", tmp_path / "bvh", "-q")
    kpe("import", tmp_path / "bvh", "-o", tmp_path / "back.h5", "--units", "cm", "-q")
    back, _, _ = read_corpus(tmp_path / "back.h5")
    worst_projection, worst, total, frames = 0.0, 0.0, 0.0, 0
    for name, x in source.items():
        projected = mean_length_projection(x, parents)[:, kp]
        worst_projection = max(worst_projection, np.linalg.norm(back[name] - projected, axis=-1).max())
        err = np.linalg.norm(back[name] - x[:, kp], axis=-1)
        worst, total, frames = max(worst, err.max()), total + err.mean(axis=-1).sum(), frames + len(x)
    print(f"{folder}: {len(source)} sequences, {frames} frames: against the source max {worst * 1000:.2f} mm, "
          f"mean {total / frames * 1000:.2f} mm; against the mean-length bones max {worst_projection * 1000:.4f} mm")
    assert worst_projection < 1e-3
    assert total / frames * 1000 < mean_mm_at_most
    # The same samples with their bones made constant come back within 1 mm everywhere.
    if attrs["skeleton"] != "humanml3d":
        name = sorted(source)[0]
        x = mean_length_projection(source[name], parents)
        write_corpus(tmp_path / "rigid.h5", {name: x}, attrs["skeleton"], fps=attrs["fps"])
        kpe("export", tmp_path / "rigid.h5", "-o", tmp_path / "rigid", "--skeleton-from", "tpose", "-q")
        kpe("import", tmp_path / "rigid", "-o", tmp_path / "rigid_back.h5", "--units", "cm", "-q")
        rigid, _, _ = read_corpus(tmp_path / "rigid_back.h5")
        assert np.linalg.norm(rigid[name] - x, axis=-1).max() < 1e-3


# --- npy and json ------------------------------------------------------------------------------

def test_npy_round_trip(tmp_path):
    x = constant_length_motion(SMPL22_PARENTS, 30, 4)
    x[:, 5] += 0.01 * np.sin(np.arange(30))[:, None]  # lengths need not be constant here
    write_corpus(tmp_path / "h.h5", {"gen/0": x * 100}, "humanml3d", fps=20.0, units="cm")
    kpe("export", tmp_path / "h.h5", "-o", tmp_path / "npy", "--format", "npy", "-q")
    a = np.load(tmp_path / "npy" / "gen" / "0.npy")
    assert a.dtype == np.float32 and a.shape == (30, 22, 3)
    # As T2M-GPT and MoMask write them: metres, y up.
    np.testing.assert_allclose(a, np.stack([x[..., 0], x[..., 2], -x[..., 1]], -1), atol=1e-6)
    kpe("import", tmp_path / "npy", "-o", tmp_path / "back.h5", "--no-sanity", "-q")  # 22 joints: HumanML3D, 20 fps, y up
    back, attrs, _ = read_corpus(tmp_path / "back.h5")
    assert attrs["skeleton"] == "humanml3d" and attrs["fps"] == 20.0
    np.testing.assert_allclose(back["gen/0"], x, atol=1e-6)


def test_json_layout(tmp_path):
    x = constant_length_motion(KP17_PARENTS, 4, 5)
    write_corpus(tmp_path / "c.h5", {'say "hi"': x}, "kp17", fps=25.0)
    kpe("export", tmp_path / "c.h5", "-o", tmp_path / "js", "--format", "json", "--up-axis", "z", "-q")
    doc = json.loads((tmp_path / "js" / 'say "hi".json').read_text())
    assert doc["name"] == 'say "hi"' and doc["skeleton"] == "kp17" and doc["fps"] == 25.0
    assert doc["units"] == "m" and doc["up_axis"] == "z"
    assert doc["joints"] == KP17_NAMES and doc["parents"] == KP17_PARENTS
    np.testing.assert_allclose(np.array(doc["frames"]), x, atol=1e-6)


# --- hostile and odd input ---------------------------------------------------------------------

def one_line_failure(done):
    assert done.returncode != 0
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    return lines[0]


def test_nan_is_one_line_and_writes_nothing(tmp_path):
    good, bad = constant_length_motion(KP17_PARENTS, 10, 6), constant_length_motion(KP17_PARENTS, 10, 7)
    bad[3, 13, 1] = np.nan
    write_corpus(tmp_path / "c.h5", {"a": good, "b": bad}, "kp17")
    line = one_line_failure(kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", ok=False))
    assert "c.h5" in line and "'b'" in line and "frame 3" in line and "joint 13" in line and "non-finite" in line
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*"))


@pytest.mark.parametrize("name", ["../escape", "/abs/path", "a//b", "a/./b", "tab\there"])
def test_names_that_leave_the_folder_are_refused(tmp_path, name):
    write_corpus(tmp_path / "c.h5", {"fine": constant_length_motion(KP17_PARENTS, 5, 1),
                                     name: constant_length_motion(KP17_PARENTS, 5, 2)}, "kp17")
    line = one_line_failure(kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", ok=False))
    assert "c.h5: sequence" in line
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*"))
    assert not (tmp_path / "escape.bvh").exists()


def test_a_symbolic_link_on_the_way_is_refused(tmp_path):
    write_corpus(tmp_path / "c.h5", {"sub/x": constant_length_motion(KP17_PARENTS, 5, 1)}, "kp17")
    (tmp_path / "out").mkdir()
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "out" / "sub").symlink_to(tmp_path / "elsewhere")
    line = one_line_failure(kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", ok=False))
    assert "symbolic link" in line
    assert not any((tmp_path / "elsewhere").iterdir())


def test_existing_outputs_need_force(tmp_path):
    write_corpus(tmp_path / "c.h5", {"a": constant_length_motion(KP17_PARENTS, 5, 1),
                                     "b": constant_length_motion(KP17_PARENTS, 5, 2)}, "kp17")
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "b.bvh").write_text("mine")
    line = one_line_failure(kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", ok=False))
    assert "b.bvh: output exists (use --force to overwrite)" in line
    assert (tmp_path / "out" / "b.bvh").read_text() == "mine" and not (tmp_path / "out" / "a.bvh").exists()
    kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", "--force", "-q")
    assert (tmp_path / "out" / "b.bvh").read_text().startswith("HIERARCHY")


def test_names_select_and_unknown_names_suggest(tmp_path):
    write_corpus(tmp_path / "c.h5", {"walk_01": constant_length_motion(KP17_PARENTS, 5, 1),
                                     "run_01": constant_length_motion(KP17_PARENTS, 5, 2)}, "kp17")
    kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", "--name", "run_01", "-q")
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["run_01.bvh"]
    line = one_line_failure(kpe("export", tmp_path / "c.h5", "-o", tmp_path / "o2", "--name", "walk", ok=False))
    assert "no sequence 'walk'; did you mean 'walk_01'?" in line
    line = one_line_failure(kpe("export", tmp_path / "c.h5", "-o", tmp_path / "o3", "--format", "npy",
                                "--skeleton-from", "tpose", ok=False))
    assert "--skeleton-from applies to --format bvh only" in line
    assert not (tmp_path / "o2").exists() and not (tmp_path / "o3").exists()


def test_zero_length_bones_export_and_come_back(tmp_path):
    x = constant_length_motion(KP17_PARENTS, 20, 8)
    x[:, 15] = x[:, 10]  # the left eye on the head
    x[:, 6] = x[:, 4]    # the right foot on the knee
    write_corpus(tmp_path / "c.h5", {"z": x}, "kp17")
    for rest in ("first-frame", "tpose"):
        kpe("export", tmp_path / "c.h5", "-o", tmp_path / rest, "--skeleton-from", rest, "-q")
        text = (tmp_path / rest / "z.bvh").read_text()
        assert "nan" not in text.lower() and "inf" not in text.lower()
        p, _ = exported_positions(tmp_path / rest, "z", KP17_NAMES)
        np.testing.assert_allclose(p / 100, np.stack([x[..., 0], x[..., 2], -x[..., 1]], -1), atol=1e-3)


def test_one_frame_sequences_and_treeless_skeletons_are_one_line(tmp_path):
    write_corpus(tmp_path / "one.h5", {"still": constant_length_motion(KP17_PARENTS, 1, 1)}, "kp17")
    line = one_line_failure(kpe("export", tmp_path / "one.h5", "-o", tmp_path / "out", ok=False))
    assert "one.h5" in line and "'still'" in line
    write_corpus(tmp_path / "x.h5", {"s": np.zeros((3, 127, 3)) + np.arange(127)[None, :, None] * 0.01}, "smplx")
    line = one_line_failure(kpe("export", tmp_path / "x.h5", "-o", tmp_path / "out", ok=False))
    assert "x.h5: skeleton 'smplx' of 127 joints has no kinematic tree" in line
    assert not (tmp_path / "out").exists()


def test_kp17_with_eyes_of_zero_exports_as_kp15(tmp_path):
    """reconstruct, interpolate and modify write the eyes kp15 input lacks as rows of 0."""
    x = constant_length_motion(KP17_PARENTS, 12, 9)
    x[:, 15:] = 0
    write_corpus(tmp_path / "c.h5", {"rec": x}, "kp17")
    kpe("export", tmp_path / "c.h5", "-o", tmp_path / "out", "-q")
    names, _, p, _ = read_bvh(tmp_path / "out" / "rec.bvh")
    assert "left_eye" not in names and "head" in names
    kpe("import", tmp_path / "out", "-o", tmp_path / "back.h5", "--units", "cm", "--no-sanity", "-q")
    back, attrs, _ = read_corpus(tmp_path / "back.h5")
    assert attrs["skeleton"] == "kp15"
    np.testing.assert_allclose(back["rec"], x[:, :15], atol=1e-3)


MODEL = pathlib.Path(__file__).parents[3] / "models" / "joint_space.h5"


@pytest.mark.skipif(not (SAMPLES.is_dir() and MODEL.is_file()), reason="no ../shared/motion-samples or model")
def test_generated_motion_comes_back_as_its_mean_length_bones(tmp_path):
    """kpe reconstruct's output (the joint space's decoder): bone lengths vary from frame to
    frame, and the export gives each bone its mean length; the round trip equals that
    skeleton within 1 mm, and the error against the decoded joints is printed."""
    kpe("import", SAMPLES / "bvh" / "cmu", "-o", tmp_path / "src.h5", "-q")
    kpe("reconstruct", tmp_path / "src.h5", "-o", tmp_path / "rec.h5", "--model", MODEL, "--device", "cpu", "-q")
    rec, attrs, _ = read_corpus(tmp_path / "rec.h5")
    assert attrs["skeleton"] == "kp17"
    kpe("export", tmp_path / "rec.h5", "-o", tmp_path / "bvh", "-q")
    kpe("import", tmp_path / "bvh", "-o", tmp_path / "back.h5", "--units", "cm", "--no-sanity", "-q")
    back, back_attrs, _ = read_corpus(tmp_path / "back.h5")
    assert back_attrs["skeleton"] == "kp15"  # the eyes kp15 input lacks are rows of 0
    errors = []
    for name, x in rec.items():
        x = x[:, :15]
        projected = mean_length_projection(x, KP17_PARENTS[:15])
        assert np.linalg.norm(back[name] - projected, axis=-1).max() < 1e-3
        errors.append(np.linalg.norm(back[name] - x, axis=-1).ravel())
    e = np.concatenate(errors) * 1000
    print(f"reconstructed CMU: against the decoded joints mean {e.mean():.2f} mm, max {e.max():.1f} mm")
