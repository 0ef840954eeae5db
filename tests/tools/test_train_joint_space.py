"""tools/train_joint_space.py end to end on a tiny corpus: 3 steps of a tiny
configuration, finite losses in its JSON log, a checkpoint it resumes from,
and an export whose four networks carry kpe's canonical names (the rules of
engine/encode/encoder_weights.h and engine/decode/decoder_weights.h, written
out here), shapes and attributes; its motion and KP decoders, read by
kpe.Decoder, equal the PyTorch decoders from [z] within 1e-4 (the training
decodes from two memory tokens with the absent one masked: the same
result). (CTest: skipped, 77, without torch, h5py
or pytest; PYTHONPATH names the built module.)"""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch")
h5py = pytest.importorskip("h5py")
import kpe  # noqa: E402  (registered only where the module is built: a broken one must fail, not skip)

TRAINER = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "train_joint_space.py")
D, FF, LAYERS = 16, 32, 2


def tiny_corpus(path):
    rng = np.random.default_rng(0)
    lengths = [40, 60, 25]
    parts = []
    for t in lengths:
        body = rng.normal(0.0, 0.3, (1, 17, 3))
        body[0, 1], body[0, 2] = [-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]  # hips apart: a facing
        drift = np.cumsum(rng.normal(0.0, 0.01, (t, 1, 3)), 0)
        parts.append((body + drift + [0.0, 0.0, 1.0]).astype(np.float32))
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    kpe.write_corpus(str(path), np.concatenate(parts), offsets, ["a", "b", "c"])


def layer_names(prefix, i, decoder):
    attention = ["in_proj_weight", "in_proj_bias", "out_proj.weight", "out_proj.bias"]
    names = [f"{prefix}.layers.{i}.self_attn.{a}" for a in attention]
    if decoder:
        names += [f"{prefix}.layers.{i}.multihead_attn.{a}" for a in attention]
    names += [f"{prefix}.layers.{i}.{l}.{p}" for l in ("linear1", "linear2") for p in ("weight", "bias")]
    norms = ("norm1", "norm2", "norm3") if decoder else ("norm1", "norm2")
    return names + [f"{prefix}.layers.{i}.{n}.{p}" for n in norms for p in ("weight", "bias")]


def expected_encoder(input_dim):
    shapes = {"skel_embedding.weight": (D, input_dim), "skel_embedding.bias": (D,), "mu_token": (D,),
              "logvar_token": (D,)}
    for i in range(LAYERS):
        for name in layer_names("seqTransEncoder", i, False):
            shapes[name] = layer_shape(name)
    return shapes


def expected_decoder(output_dim):
    shapes = {"finallayer.weight": (output_dim, D), "finallayer.bias": (output_dim,)}
    for i in range(LAYERS):
        for name in layer_names("seqTransDecoder", i, True):
            shapes[name] = layer_shape(name)
    return shapes


def layer_shape(name):
    last = name.split(".", 3)[3]
    return {"in_proj_weight": (3 * D, D), "in_proj_bias": (3 * D,), "out_proj.weight": (D, D), "out_proj.bias": (D,),
            "linear1.weight": (FF, D), "linear1.bias": (FF,), "linear2.weight": (D, FF), "linear2.bias": (D,)}.get(
        last.split(".", 1)[1] if last.startswith(("self_attn", "multihead_attn")) else last, (D,))


def run(*args):
    done = subprocess.run([sys.executable, TRAINER, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """3 steps of a tiny configuration: (run folder, export, JSON log)."""
    tmp_path = tmp_path_factory.mktemp("train")
    corpus, run_dir, model = tmp_path / "c.h5", tmp_path / "run", tmp_path / "m.h5"
    tiny_corpus(corpus)
    tiny = ["--d-model", D, "--nhead", 2, "--layers", LAYERS, "--ff", FF, "--batch", 4, "--min-frames", 5,
            "--max-frames", 12, "--stats-windows", 20, "--threads", 1, "--device", "cpu", "--log-every", 1]
    log = run("--corpus", corpus, "--out", run_dir, "--steps", 3, *tiny, "--export", model)
    return run_dir, model, log


def test_losses_are_finite_every_step(trained):
    steps = [entry for entry in trained[2] if "loss" in entry]
    assert [s["step"] for s in steps] == [1, 2, 3]
    for entry in steps:
        for key in ("loss", "motion", "kp", "joints", "kl", "distribution", "embedding"):
            assert math.isfinite(entry[key]), (key, entry)


def test_export_has_the_canonical_names_shapes_and_attributes(trained):
    with h5py.File(trained[1], "r") as f:
        for group, expected, kind in (("motion_encoder", expected_encoder(51), "raw"),
                                      ("kp_encoder", expected_encoder(392), "kp")):
            g = f[group]
            assert {k: g[k].shape for k in g} == expected, group
            assert all(g[k].dtype == np.float32 for k in g)
            attrs = dict(g.attrs)
            assert attrs["architecture"] == "temos" and attrs["input_kind"] == kind
            assert (attrs["d_model"], attrs["nhead"], attrs["num_layers"], attrs["dim_feedforward"]) == (D, 2, LAYERS, FF)
            assert attrs["input_dim"] == expected["skel_embedding.weight"][1] and attrs["activation"] == "gelu"
            assert attrs["norm_first"] == 0 and attrs["layer_norm_eps"] == pytest.approx(1e-5)
        for group, expected, kind in (("motion_decoder", expected_decoder(51), "raw"),
                                      ("kp_decoder", expected_decoder(392), "kp")):
            g = f[group]
            assert {k: g[k].shape for k in g} == expected, group
            attrs = dict(g.attrs)
            assert attrs["architecture"] == "actor" and attrs["output"] == kind
            assert attrs["output_dim"] == expected["finallayer.bias"][0] and attrs["num_layers"] == LAYERS
        assert f["mean"].shape == (51,) and f["std"].shape == (51,) and (f["std"][()] > 0).all()
        assert f.attrs["fps"] == 15.0 and f.attrs["frame_step"] == 2 and f.attrs["skeleton"] == "kp17"
        assert f.attrs["feature_dim"] == 51 and f.attrs["steps"] == 3


def test_checkpoint_holds_the_exported_weights_and_resumes(trained):
    run_dir, model, _ = trained
    checkpoint = torch.load(run_dir / "checkpoint.pt", map_location="cpu")
    assert checkpoint["step"] == 3
    with h5py.File(model, "r") as f:
        np.testing.assert_array_equal(checkpoint["model"]["motion_encoder.mu_token"].numpy(),
                                      f["motion_encoder/mu_token"][()])
    resumed = run_dir.parent / "resumed"  # a copy: the run's own checkpoint stays at step 3
    resumed.mkdir()
    (resumed / "checkpoint.pt").write_bytes((run_dir / "checkpoint.pt").read_bytes())
    log = run("--resume", resumed / "checkpoint.pt", "--steps", 4, "--threads", 1, "--device", "cpu", "--log-every", 1)
    assert [e["step"] for e in log if "loss" in e] == [4]


def test_engine_decoders_equal_the_pytorch_decoders(trained, tmp_path):
    sys.path.insert(0, os.path.join(os.path.dirname(TRAINER)))
    from joint_space_model import JointSpace
    run_dir, model, _ = trained
    checkpoint = torch.load(run_dir / "checkpoint.pt", map_location="cpu")
    c = checkpoint["config"]
    net = JointSpace(51, 392, c["d_model"], c["nhead"], c["layers"], c["ff"], c["dropout"])
    net.load_state_dict(checkpoint["model"])
    net.eval()
    z = torch.from_numpy(np.random.default_rng(1).normal(size=(3, D)).astype(np.float32))
    lengths = np.array([5, 9, 1])
    for group, decoder in (("motion_decoder", net.motion_decoder), ("kp_decoder", net.kp_decoder)):
        single = tmp_path / f"{group}.h5"
        with h5py.File(model, "r") as f, h5py.File(single, "w") as g:
            f.copy(group, g, name="decoder")  # the /decoder layout kpe decode reads
        out = kpe.Decoder(str(single), device="cpu").decode(z.numpy(), lengths)
        with torch.no_grad():
            for b, length in enumerate(lengths):
                memory = torch.stack((z[b:b + 1], torch.zeros(1, D)))  # z, then an absent (masked) token
                given = torch.tensor([[True, False]])
                expected = decoder(memory, given, torch.ones(1, length, dtype=torch.bool))[0].numpy()
                got = out["out"][out["offsets"][b]:out["offsets"][b + 1]]
                np.testing.assert_allclose(got, expected, atol=1e-4, err_msg=f"{group} sequence {b}")
