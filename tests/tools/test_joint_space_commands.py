"""kpe reconstruct, interpolate and modify on a tiny joint-space model with
random weights, written by the training script's classes and exporter
(joint_space_reference.py), against the same pipeline in PyTorch: the
engine's encoders and decoders (from [z_m], [z_p] and [z_m, z_p]) within
1e-4 on the CPU and on every Vulkan device; known frames of interpolate
equal to the input exactly; CPU and Vulkan within 1e-3 m; the input's
names, frame counts and rates; bad inputs refused in one line naming the
file and the item, nothing written. (CTest: skipped, 77, without torch,
h5py or pytest; PYTHONPATH names the built module, KPE_BINARY the kpe.)"""
import os
import subprocess

import numpy as np
import pytest

torch = pytest.importorskip("torch")
h5py = pytest.importorskip("h5py")
import kpe  # noqa: E402  (registered only where the module is built: a broken one must fail, not skip)

import joint_space_reference as R  # noqa: E402

KPE = os.environ.get("KPE_BINARY", "kpe")
RATES = [30.0, 60.0, 30.0]
LENGTHS = [40, 61, 25]
DEVICES = ["cpu"] + [d["device"] for d in kpe.devices() if d["device"].startswith("vulkan")]


def clip_corpus(path, rates=RATES):
    rng = np.random.default_rng(0)
    parts = []
    for t in LENGTHS:
        body = rng.normal(0.0, 0.3, (1, 17, 3))
        body[0, 1], body[0, 2] = [-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]  # hips apart: a facing
        parts.append((body + np.cumsum(rng.normal(0.0, 0.01, (t, 1, 3)), 0) + [0.0, 0.0, 1.0]).astype(np.float32))
    offsets = np.concatenate([[0], np.cumsum(LENGTHS)]).astype(np.int64)
    kpe.write_corpus(str(path), np.concatenate(parts), offsets, ["walk_001", "b", "c"],
                     sequence_fps=np.array(rates), force=True)
    return np.concatenate(parts), offsets


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("joint")
    model, mean, std = R.tiny_model(d / "model.h5")
    joints, offsets = clip_corpus(d / "corpus.h5")
    return {"dir": d, "model": d / "model.h5", "corpus": d / "corpus.h5", "torch": (model, mean, std),
            "joints": joints, "offsets": offsets}


def run(*args, ok=True):
    done = subprocess.run([KPE, *map(str, args), "-q"], capture_output=True, text=True)
    if ok:
        assert done.returncode == 0, done.stderr
    return done


def at_rate(rows, fps, frames, out_fps):
    """rows [T, ...] at fps -> [frames, ...] at out_fps, linear in time, ends held (frame_times.h)."""
    flat = rows.reshape(len(rows), -1)
    t = np.clip(np.arange(frames) * fps / out_fps, 0, len(rows) - 1)
    a = np.floor(t + 1e-9).astype(int).clip(0, len(rows) - 1)
    b = np.minimum(a + 1, len(rows) - 1)
    w = (t - a)[:, None]
    return (flat[a] + w * (flat[b] - flat[a])).reshape(frames, *rows.shape[1:])


def representation(joints30, offsets30):
    r = kpe.motion_representation(joints30, offsets30, skeleton="kp17")
    return r


def back_to_source(features, r, files, rates=RATES):
    j15 = kpe.joints_from_representation(features, r["offsets"], r["rotation"], r["translation"], skeleton="kp17")
    out = []
    for n, (t, fps) in enumerate(zip(LENGTHS, rates)):
        out.append(at_rate(j15[r["offsets"][n]:r["offsets"][n + 1]], 15.0, t, fps))
    return np.concatenate(out)


def conformed(files):
    c = kpe.conform(files["joints"], skeleton="kp17", fps=np.array(RATES), offsets=files["offsets"])
    return c["joints"], c["offsets"]


@pytest.mark.parametrize("device", DEVICES)
def test_reconstruct_equals_pytorch(files, device):
    out = files["dir"] / f"r_{device}.h5"
    run("reconstruct", files["corpus"], "-o", out, "--model", files["model"], "--device", device, "--batch", 2)
    model, mean, std = files["torch"]
    j30, o30 = conformed(files)
    r = representation(j30, o30)
    expected = back_to_source(R.reconstruct_features(model, mean, std, r["features"], r["offsets"]), r, files)
    with h5py.File(out) as f:
        assert list(f["offsets"][:]) == list(files["offsets"])
        assert [n.decode() for n in f["names"][:]] == ["walk_001", "b", "c"]
        assert list(f["fps"][:]) == RATES and f.attrs["skeleton"] == "kp17"
        got = f["joints"][:]
    assert np.isfinite(got).all()
    assert np.abs(got - expected).max() < 1e-4


@pytest.mark.parametrize("device", DEVICES)
def test_reconstruct_kp_equals_pytorch(files, device):
    out = files["dir"] / f"rk_{device}.h5"
    run("reconstruct", files["corpus"], "-o", out, "--model", files["model"], "--device", device, "--kp")
    model, _, _ = files["torch"]
    j30, o30 = conformed(files)
    kp30 = kpe.extract(j30, offsets=o30, device="cpu").astype(np.float32)
    starts = [np.arange(a, b, 2) for a, b in zip(o30[:-1], o30[1:])]
    kp15 = np.concatenate([kp30[s] for s in starts])
    o15 = np.concatenate([[0], np.cumsum([len(s) for s in starts])])
    z_p = R.encode(model.kp_encoder, kp15, o15)
    values = R.decode(model.kp_decoder, [[z] for z in z_p], np.diff(o15))
    expected = np.concatenate([at_rate(values[o15[n]:o15[n + 1]], 15.0, o30[n + 1] - o30[n], 30.0)
                               for n in range(len(LENGTHS))])
    with h5py.File(out) as f:
        got = f["kp"][:]
        assert list(f["offsets"][:]) == list(o30)
    clear = np.abs(np.abs(expected) - 0.5) > 1e-3  # cells not at the class threshold
    assert clear.mean() > 0.9
    assert (got[clear] == R.classes(expected)[clear]).all()


def fill(rows, known):
    """Linear interpolation of unknown rows between known ones, ends held (gaps.h fill_gaps)."""
    idx = np.flatnonzero(known)
    flat = rows.reshape(len(rows), -1).copy()
    for c in range(flat.shape[1]):
        flat[:, c] = np.interp(np.arange(len(rows)), idx, flat[idx, c])
    return flat.reshape(rows.shape).astype(np.float32)


def join(decoded, given, known):
    """gaps.h join_seams: residuals at the bounding known frames blended across each gap."""
    out = decoded.copy()
    idx = np.flatnonzero(known)
    residual = (given - decoded).reshape(len(given), -1)
    for c in range(residual.shape[1]):
        corr = np.interp(np.arange(len(given)), idx, residual[idx, c])
        out.reshape(len(given), -1)[:, c] += corr
    out[known] = given[known]
    return out


def test_interpolate_equals_pytorch_known_frames_exact(files, tmp_path):
    rates = [30.0, 30.0, 30.0]
    corpus = tmp_path / "c30.h5"
    joints, offsets = clip_corpus(corpus, rates)
    rng = np.random.default_rng(1)
    masked = (rng.random(len(joints)) < 0.5).astype(np.int8)
    masked[offsets[:-1]] = 0  # a known frame in every sequence
    with h5py.File(tmp_path / "mask.h5", "w") as f:
        f["mask"] = masked
    outputs = {}
    for device in DEVICES:
        outputs[device] = tmp_path / f"i_{device}.h5"
        run("interpolate", corpus, "-o", outputs[device], "--model", files["model"], "--mask", tmp_path / "mask.h5",
            "--device", device)
    known = masked == 0
    model, mean, std = files["torch"]
    filled = np.concatenate([fill(joints[a:b], known[a:b]) for a, b in zip(offsets[:-1], offsets[1:])])
    kp30 = kpe.extract(filled, offsets=offsets, device="cpu").astype(np.float32)
    r = representation(filled, offsets)
    even = np.concatenate([np.arange(a, b, 2) for a, b in zip(offsets[:-1], offsets[1:])])
    features = R.interpolate_features(model, mean, std, r["features"], kp30[even], known[even], r["offsets"])
    decoded = back_to_source(features, r, files, rates)
    expected = np.concatenate([join(decoded[a:b], joints[a:b], known[a:b]) for a, b in zip(offsets[:-1], offsets[1:])])
    results = {d: h5py.File(p)["joints"][:] for d, p in outputs.items()}
    for device, got in results.items():
        assert np.isfinite(got).all()
        assert np.array_equal(got[known], joints[known]), device  # known frames exactly as given
        assert np.abs(got - expected).max() < 1e-4, device
    for device, got in results.items():
        assert np.abs(got - results["cpu"]).max() < 1e-3


def test_interpolate_random_mask_and_modify(files, tmp_path):
    out = tmp_path / "i.h5"
    run("interpolate", files["corpus"], "-o", out, "--model", files["model"], "--mask-ratio", 0.5, "--seed", 3)
    again = tmp_path / "i2.h5"
    run("interpolate", files["corpus"], "-o", again, "--model", files["model"], "--mask-ratio", 0.5, "--seed", 3)
    a, b = h5py.File(out)["joints"][:], h5py.File(again)["joints"][:]
    assert np.array_equal(a, b)  # a seed gives the same mask
    equal = np.all(a == files["joints"], axis=(1, 2))
    # the known frames of the 30 fps sequences are the input's: about half of their frames
    assert 0.3 < equal[:40].mean() < 0.7
    modified = tmp_path / "m.h5"
    run("modify", files["corpus"], "-o", modified, "--model", files["model"],
        "--edit", "walk_001 pp:left_wrist:ud +1 10 30", "--edit", "b left wrist moves downwards -1 0 20")
    got = h5py.File(modified)["joints"][:]
    outside = np.ones(len(got), bool)
    outside[10:31] = False
    outside[40:61] = False
    assert np.array_equal(got[outside], files["joints"][outside])  # frames outside the spans are the input's
    assert np.isfinite(got).all() and not np.array_equal(got[10:31], files["joints"][10:31])


def refused(files, *args, item):
    out = files["dir"] / "refused.h5"
    done = run(*args[:1], files["corpus"] if len(args) < 2 or args[1] is None else args[1], "-o", out,
               *args[2:], ok=False)
    assert done.returncode != 0
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and item in lines[0], done.stderr
    assert not out.exists() and not any(p.name.startswith(".refused") for p in files["dir"].iterdir())
    return lines[0]


def test_bad_inputs(files, tmp_path):
    for group in ("motion_encoder", "kp_encoder", "motion_decoder", "kp_decoder"):
        broken = tmp_path / f"no_{group}.h5"
        with h5py.File(files["model"]) as src, h5py.File(broken, "w") as dst:
            for key in src:
                if key != group:
                    src.copy(key, dst)
            dst.attrs.update(src.attrs)
        line = refused(files, "reconstruct", None, "--model", broken, item=group)
        assert str(broken) in line
    other = tmp_path / "smpl_model.h5"
    R.tiny_model(other, skeleton="smpl")
    assert "skeleton" in refused(files, "reconstruct", None, "--model", other, item=str(files["corpus"]))
    m = ("--model", files["model"])
    refused(files, "modify", None, *m, "--edit", "walk_001 pp:left_wrist:sideways +1 1 5", item="unknown phrase")
    refused(files, "modify", None, *m, "--edit", "nobody pp:left_wrist:ud +1 1 5", item="'nobody'")
    refused(files, "modify", None, *m, "--edit", "walk_001 pp:left_wrist:ud +1 30 40", item="outside sequence")
    refused(files, "modify", None, *m, "--edit", "walk_001 pp:left_wrist:ud +2 1 5", item="sign")
    refused(files, "modify", None, *m, "--edit", "walk_001 pp:left_wrist:ud +1 11 11", item="15 fps")
    for name, mask in (("two", np.full(126, 2, np.int8)), ("short", np.zeros(5, np.int8)),
                       ("all", np.ones(126, np.int8))):
        path = tmp_path / f"mask_{name}.h5"
        with h5py.File(path, "w") as f:
            f["mask"] = mask
        assert str(path) in refused(files, "interpolate", None, *m, "--mask", path, item="mask" if name != "all"
                                    else "every frame masked")
    refused(files, "interpolate", None, *m, item="--mask-ratio")
    flat = tmp_path / "flat.h5"
    joints = np.zeros((20, 17, 3), np.float32)
    joints[..., 2] = 1.0  # every joint at one point: no facing
    kpe.write_corpus(str(flat), joints, np.array([0, 20]), ["flat one"])
    refused(files, "reconstruct", flat, *m, item="sequence 'flat one': frame 0")
    refused(files, "reconstruct", None, *m, "--device", "tpu", item="unknown device")
