"""tools/export_model.py on every source: checkpoints in each project's own
names (written here from the encoder fixtures, tests/data/encode, whose
/encoder and /decoder the projects' classes computed through) export to
exactly the fixtures' tensors and attributes; a module's nhead, activation
and norm_first are read from it and a contradicting option is refused; a
module saved whole whose class is gone is one line; --check passes on a good
export and exits 1 on a module kpe cannot match. (CTest: skipped, 77,
without torch, h5py or pytest; the --check tests of encoders skip until the
kpe of KPE_BINARY has `kpe encode`.)"""
import glob
import json
import os
import subprocess
import sys

import pytest

torch = pytest.importorskip("torch")
h5py = pytest.importorskip("h5py")
np = pytest.importorskip("numpy")

HERE = os.path.dirname(os.path.abspath(__file__))
EXPORTER = os.path.join(HERE, "..", "..", "tools", "export_model.py")
FIXTURES = sorted(glob.glob(os.path.join(HERE, "..", "data", "encode", "*.h5")))
KPE = os.environ.get("KPE_BINARY")
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
from export_check import has_command  # noqa: E402  (the exporter's own test of a command)


def run_exporter(*args, cwd, env=None):
    done = subprocess.run([sys.executable, EXPORTER, *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          env=dict(os.environ, PYTHONPATH=HERE, **(env or {})))
    return done.returncode, done.stdout, done.stderr


def expect_refused(cwd, args, named, *words, env=None):
    status, out, err = run_exporter(*args, cwd=cwd, env=env)
    assert status == 1, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"export_model.py: {named}: "), err
    for word in words:
        assert word in lines[0], lines[0]
    assert not os.path.exists(os.path.join(cwd, "out.h5"))
    assert not [n for n in os.listdir(cwd) if ".export-tmp-" in n]


def group(f, name):
    g = f[name]
    attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
    return {k: g[k][()] for k in g}, attrs


def t(array):
    return torch.from_numpy(np.array(array, dtype=np.float32))


def table(rows, d):
    return torch.zeros(rows, 1, d)  # a positional buffer: the exporter drops it


def source_checkpoint(path):
    """(source, checkpoint object) of a fixture in its project's own names:
    the inverse of the mapping under test, written from each class's
    state_dict names, with the other models of a checkpoint beside it."""
    with h5py.File(path) as f:
        enc, attrs = group(f, "encoder")
        dec = group(f, "decoder")[0] if "decoder" in f else {}
    d = attrs["d_model"]
    architecture = attrs["architecture"]
    if architecture == "temos":
        state = {"motionencoder." + k: t(v) for k, v in enc.items()}
        state["motionencoder.sequence_pos_encoding.pe"] = table(5000, d)
        # TEMOS's text encoder has the motion encoder's names: it must not be taken.
        state.update({"textencoder." + k: t(v) + 1 for k, v in enc.items()})
        for k, v in dec.items():
            state["motiondecoder." + k.replace("finallayer.", "final_layer.")] = t(v)
        if dec:
            state["motiondecoder.sequence_pos_encoding.pe"] = table(5000, d)
        return "temos", {"state_dict": state, "epoch": 3}
    if architecture == "tmr":
        rename = {"skel_embedding.weight": "projection.weight", "skel_embedding.bias": "projection.bias"}
        state = {rename.get(k, k): t(v) for k, v in enc.items() if not k.endswith("_token")}
        state["tokens"] = torch.stack([t(enc[k]) for k in ("mu_token", "logvar_token") if k in enc])
        if "logvar_token" in enc:
            return "tmr", state  # motion_encoder.pt: the ACTORStyleEncoder state_dict itself
        both = {"motion_encoder." + k: v for k, v in state.items()}
        both.update({"text_encoder." + k: v + 1 for k, v in state.items()})
        return "tmr", {"state_dict": both}
    if architecture == "actor":
        rename = {"mu_token": "muQuery", "logvar_token": "sigmaQuery"}
        state = {"encoder." + rename.get(k, k).replace("skel_embedding.", "skelEmbedding."): t(v)
                 for k, v in enc.items()}
        state["encoder.sequence_pos_encoder.pe"] = table(5000, d)
        return "actor", state
    state = {"vae." + k: t(v) for k, v in {**enc, **dec}.items()}
    state["denoiser.time_embedding.linear_1.weight"] = torch.zeros(4, 4)
    return "mld", {"state_dict": state}


def options(attrs, kind_option):
    args = ["--nhead", attrs["nhead"], "--activation", attrs["activation"], "--layer-norm-eps",
            attrs["layer_norm_eps"], kind_option, attrs.get("input_kind", attrs.get("output"))]
    return args + (["--norm-first"] if attrs["norm_first"] else [])


def assert_same_groups(exported, fixture):
    with h5py.File(exported) as a, h5py.File(fixture) as b:
        assert sorted(a) == sorted(n for n in ("encoder", "decoder") if n in b)
        for name in a:
            (ta, aa), (tb, ab) = group(a, name), group(b, name)
            assert sorted(ta) == sorted(tb), name
            for k in tb:
                assert np.array_equal(ta[k], tb[k]), f"{name}/{k}"
            assert aa == ab, name


@pytest.mark.parametrize("path", FIXTURES, ids=[os.path.basename(p)[:-3] for p in FIXTURES])
def test_each_project_checkpoint_exports_the_fixtures_tensors_and_attributes(path, tmp_path):
    source, checkpoint = source_checkpoint(path)
    torch.save(checkpoint, tmp_path / "model.ckpt")
    with h5py.File(path) as f:
        attrs = group(f, "encoder")[1]
    status, out, err = run_exporter("--source", source, "model.ckpt", "-o", "out.h5",
                                    *options(attrs, "--input-kind"), cwd=tmp_path)
    assert status == 0, err
    assert_same_groups(tmp_path / "out.h5", path)


@pytest.mark.parametrize("path", FIXTURES, ids=[os.path.basename(p)[:-3] for p in FIXTURES])
def test_canonical_names_export_as_the_module_source(path, tmp_path):
    with h5py.File(path) as f:
        enc, attrs = group(f, "encoder")
    torch.save({k: t(v) for k, v in enc.items()}, tmp_path / "canonical.pt")
    status, _, err = run_exporter("canonical.pt", "-o", "out.h5", *options(attrs, "--input-kind"), cwd=tmp_path)
    assert status == 0, err
    with h5py.File(tmp_path / "out.h5") as f:
        # The architecture from the names alone: a TMR VAE's canonical names are TEMOS's (the same computation).
        if attrs["architecture"] == "tmr" and "logvar_token" in enc:
            attrs["architecture"] = "temos"
        assert group(f, "encoder")[1] == attrs
        assert "decoder" not in f


def test_tmr_encoder_and_decoder_files_make_one_vae_file(tmp_path):
    torch.manual_seed(0)
    encoder = {"projection.weight": torch.randn(8, 5), "projection.bias": torch.randn(8), "tokens": torch.randn(2, 8)}
    encoder.update({f"seqTransEncoder.layers.0.{k}": v for k, v in
                    torch.nn.TransformerEncoderLayer(8, 2, 16).state_dict().items()})
    decoder = {f"seqTransDecoder.layers.0.{k}": v for k, v in
               torch.nn.TransformerDecoderLayer(8, 2, 16).state_dict().items()}
    decoder.update({"final_layer.weight": torch.randn(5, 8), "final_layer.bias": torch.randn(5)})
    torch.save(encoder, tmp_path / "motion_encoder.pt")
    torch.save(decoder, tmp_path / "motion_decoder.pt")
    status, _, err = run_exporter("--source", "tmr", "motion_encoder.pt", "motion_decoder.pt", "-o", "vae.h5",
                                  "--nhead", 2, cwd=tmp_path)
    assert status == 0, err
    with h5py.File(tmp_path / "vae.h5") as f:
        assert np.array_equal(f["encoder/logvar_token"][()], encoder["tokens"][1].numpy())
        assert np.array_equal(f["encoder/skel_embedding.weight"][()], encoder["projection.weight"].numpy())
        assert np.array_equal(f["decoder/finallayer.weight"][()], decoder["final_layer.weight"].numpy())
        assert f["encoder"].attrs["architecture"] == "tmr" and f["decoder"].attrs["architecture"] == "actor"
    torch.save({"tokens": torch.zeros(2, 8)}, tmp_path / "again.pt")
    expect_refused(tmp_path, ["--source", "tmr", "motion_encoder.pt", "again.pt", "-o", "out.h5"], "again.pt",
                   "tokens is also in motion_encoder.pt")


@pytest.mark.parametrize("source, state, words", [
    ("actor", {"encoder.mu_layer.weight": torch.zeros(8, 8)}, ["average_encoder"]),
    ("mld", {"vae.dist_layer.weight": torch.zeros(16, 8)}, ["MLP_DIST"]),
    ("mld", {"vae.global_motion_token": torch.zeros(4, 8)}, ["global_motion_token has shape [4, 8]"]),
    ("tmr", {"tokens": torch.zeros(3, 8)}, ["tokens has shape [3, 8]"]),
])
def test_unsupported_variants_are_one_line(tmp_path, source, state, words):
    layer = {f"seqTransEncoder.layers.0.{k}": v for k, v in torch.nn.TransformerEncoderLayer(8, 2, 16).state_dict().items()}
    prefix = {"actor": "encoder.", "mld": "vae.", "tmr": ""}[source]
    if source == "mld":
        layer = {f"encoder.middle_block.{k[len('seqTransEncoder.layers.0.'):]}": v for k, v in layer.items()}
    torch.save({**{prefix + k: v for k, v in layer.items()}, **state}, tmp_path / "variant.pt")
    expect_refused(tmp_path, ["--source", source, "variant.pt", "-o", "out.h5"], "variant.pt", *words)


def standin(**arguments):
    return {"KPE_STANDIN": json.dumps(arguments)}


def test_a_modules_hyperparameters_are_read_from_it(tmp_path):
    status, _, err = run_exporter("--source", "temos", "--module", "project_standins:build", "-o", "out.h5",
                                  cwd=tmp_path, env=standin(num_heads=2, activation="relu", latent_dim=16))
    assert status == 0, err
    with h5py.File(tmp_path / "out.h5") as f:
        for name in ("encoder", "decoder"):
            attrs = group(f, name)[1]
            assert (attrs["nhead"], attrs["activation"], attrs["norm_first"], attrs["d_model"]) == (2, "relu", 0, 16)
    status, _, err = run_exporter("--source", "temos", "--module", "project_standins:build", "-o", "same.h5",
                                  "--nhead", 2, "--activation", "relu", cwd=tmp_path,
                                  env=standin(num_heads=2, activation="relu", latent_dim=16))
    assert status == 0, err  # options that agree with the module are fine


@pytest.mark.parametrize("args, words", [
    (["--nhead", 4], ["--nhead 4 contradicts the module's 2", "num_heads"]),
    (["--activation", "gelu"], ["--activation gelu contradicts the module's relu"]),
    (["--norm-first"], ["--norm-first contradicts the module's post-norm layers"]),
    (["--layer-norm-eps", 1e-6], ["--layer-norm-eps 1e-06 contradicts the module's 1e-05"]),
])
def test_an_option_contradicting_the_module_is_refused(tmp_path, args, words):
    expect_refused(tmp_path, ["--source", "temos", "--module", "project_standins:build", "-o", "out.h5", *args],
                   "project_standins:build", *words, "leave", env=standin(num_heads=2, activation="relu"))


def test_a_module_saved_whole_whose_class_is_gone_is_one_line(tmp_path):
    (tmp_path / "gone_model.py").write_text("import torch\nclass Gone(torch.nn.Module):\n"
                                            "    def __init__(self):\n        super().__init__()\n"
                                            "        self.finallayer = torch.nn.Linear(3, 2)\n")
    subprocess.run([sys.executable, "-c", "import torch, gone_model; torch.save(gone_model.Gone(), 'whole.pt')"],
                   cwd=tmp_path, check=True)
    (tmp_path / "gone_model.py").unlink()
    (tmp_path / "loader.py").write_text("import torch\ndef build():\n    return torch.load('whole.pt')\n")
    expect_refused(tmp_path, ["--module", "loader:build", "-o", "out.h5"], "loader:build",
                   "saved whole", "No module named 'gone_model'", "state_dict()", "PYTHONPATH")


def kpe_has(command):
    if not KPE:
        pytest.skip("KPE_BINARY (the kpe --check runs) is not set")
    # This kpe has every command the exporter checks against: a missing one is a failure.
    assert has_command(KPE, command), f"{KPE} has no `kpe {command}`"


@pytest.mark.parametrize("parts", ["decoder", "encoder", "both"])
def test_check_passes_on_a_good_export(tmp_path, parts):
    kpe_has("decode")
    if parts != "decoder":
        kpe_has("encode")
    status, out, err = run_exporter("--source", "temos", "--module", "project_standins:build", "-o", "out.h5",
                                    "--check", "--kpe", KPE, cwd=tmp_path, env=standin(parts=parts, num_heads=2))
    assert status == 0, err
    assert "agrees with the module within 1e-4" in out and os.path.exists(tmp_path / "out.h5")


@pytest.mark.parametrize("parts, what", [("decoder", "(decoder output)"), ("encoder", "(encoder ")])
def test_check_fails_on_a_module_kpe_cannot_match(tmp_path, parts, what):
    # Its positional buffer is off TEMOS's table, which kpe computes: the export cannot say it.
    kpe_has("decode" if parts == "decoder" else "encode")
    expect_refused(tmp_path, ["--source", "temos", "--module", "project_standins:build", "-o", "out.h5", "--check",
                              "--kpe", KPE], "project_standins:build", "--check: kpe on the CPU differs from the "
                   "module by up to", what, "more than 0.0001", env=standin(parts=parts, shift_table=0.01))


def test_check_needs_a_module_and_a_project_source(tmp_path):
    source, checkpoint = source_checkpoint(FIXTURES[0])
    torch.save(checkpoint, tmp_path / "model.ckpt")
    expect_refused(tmp_path, ["--source", source, "model.ckpt", "-o", "out.h5", "--check"], "model.ckpt",
                   "--check runs the model's own forward pass", "--module")
    expect_refused(tmp_path, ["--module", "project_standins:build", "-o", "out.h5", "--check"],
                   "project_standins:build", "--source temos, tmr, actor or mld")


def test_check_without_a_kpe_is_one_line(tmp_path):
    expect_refused(tmp_path, ["--source", "temos", "--module", "project_standins:build", "-o", "out.h5", "--check",
                              "--kpe", tmp_path / "no-kpe"], "project_standins:build", "cannot run",
                   "--kpe PATH", env=standin(parts="decoder"))
