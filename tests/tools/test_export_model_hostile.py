"""tools/export_model.py on checkpoints built to attack it: a pickle that
would run a command, a module saved whole, storages declaring more than
they hold, damaged and foreign files; and on outputs it must not write
(an existing file without --force, the checkpoint itself, also through a
link). Each is refused with exit status 1 and one line on stderr naming the
file, runs no code from the file, stays within a memory budget, and leaves
no output or temporary file behind. (CTest: skipped, 77, without torch,
h5py or pytest in /usr/bin/python3.)"""
import os
import pickle
import subprocess
import sys
import zipfile

import pytest

torch = pytest.importorskip("torch")
h5py = pytest.importorskip("h5py")

EXPORTER = os.environ.get("KPE_EXPORTER",
                          os.path.join(os.path.dirname(__file__), "..", "..", "tools", "export_model.py"))
# Peak RSS of one export of these tiny files: torch's import is most of it.
MEMORY_BUDGET_KIB = 1 << 20


def run_exporter(*args, cwd=None, env=None):
    """(exit status, stdout, stderr, peak RSS in KiB) of the exporter."""
    out_path, err_path = os.path.join(cwd or ".", ".stdout"), os.path.join(cwd or ".", ".stderr")
    with open(out_path, "w") as out, open(err_path, "w") as err:
        child = subprocess.Popen([sys.executable, EXPORTER, *map(str, args)], stdout=out, stderr=err, cwd=cwd,
                                 env=env)
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
    with open(out_path) as out, open(err_path) as err:
        result = child.returncode, out.read(), err.read(), usage.ru_maxrss
    os.unlink(out_path)
    os.unlink(err_path)
    return result


def build_decoder():
    torch.manual_seed(0)
    sys.path.insert(0, os.path.dirname(EXPORTER))
    try:
        from export_self_test import ActorStyleDecoder
    finally:
        sys.path.pop(0)
    return ActorStyleDecoder.build(8, 2, 1, 16, 5, "gelu", False, 1e-5, 0)


@pytest.fixture
def work(tmp_path):
    """A directory with a good checkpoint, good.pt (a state_dict)."""
    torch.save(build_decoder().state_dict(), tmp_path / "good.pt")
    return tmp_path


def leftovers(directory):
    return sorted(os.listdir(directory))


def expect_refused(directory, args, named, *words):
    """Runs the exporter in `directory`: exit 1, nothing on stdout, one line
    "export_model.py: NAMED: ..." holding each of `words`, peak RSS under
    the budget, and no file left that was not there before (a --module's
    __pycache__ aside)."""
    before = set(os.listdir(directory))
    status, out, err, rss = run_exporter(*args, cwd=directory)
    assert status == 1, err
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and err.endswith("\n"), err
    assert lines[0].startswith(f"export_model.py: {named}: "), lines[0]
    for word in words:
        assert word in lines[0], lines[0]
    assert rss < MEMORY_BUDGET_KIB
    left = set(os.listdir(directory)) - before - {"__pycache__"}
    assert not left, f"left behind: {left}"
    return lines[0]


class RunsACommand:
    """Unpickling this calls os.system: it creates the file MARKER."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


# ---- no code from the checkpoint --------------------------------------------

@pytest.mark.parametrize("container", ["alone", "beside_a_state_dict", "inside_a_tensor_list"])
def test_a_pickle_that_would_run_a_command_is_refused_and_runs_nothing(work, container):
    marker = work / "MARKER"
    evil = RunsACommand(marker)
    state = build_decoder().state_dict()
    obj = {"alone": evil, "beside_a_state_dict": {"state_dict": state, "hyper_parameters": evil},
           "inside_a_tensor_list": {**state, "finallayer.bias": [evil]}}[container]
    torch.save(obj, work / "evil.pt")
    line = expect_refused(work, ["evil.pt", "-o", "out.h5"], "evil.pt", "posix.system", "state_dict()")
    assert not marker.exists()
    assert "\n" not in line


def test_a_plain_pickle_that_would_run_a_command_is_refused_and_runs_nothing(work):
    marker = work / "MARKER"
    (work / "evil.pkl").write_bytes(pickle.dumps(RunsACommand(marker)))
    expect_refused(work, ["evil.pkl", "-o", "out.h5"], "evil.pkl", "not a zip archive")
    assert not marker.exists()


def test_a_module_saved_whole_is_refused_with_what_to_do(work):
    torch.save(build_decoder(), work / "whole.pt")
    expect_refused(work, ["whole.pt", "-o", "out.h5"], "whole.pt", "torch.nn.modules.module.Module",
                   "save its state_dict() instead", "--module")


def test_a_module_built_by_a_named_factory_is_exported(work):
    (work / "my_model.py").write_text(
        "import sys\n"
        f"sys.path.insert(0, {os.path.dirname(os.path.abspath(EXPORTER))!r})\n"
        "from export_self_test import ActorStyleDecoder\n"
        "import torch\n"
        "def build():\n"
        "    torch.manual_seed(0)\n"
        "    return ActorStyleDecoder.build(8, 2, 1, 16, 5, 'gelu', False, 1e-5, 0)\n")
    status, _, err, _ = run_exporter("--module", "my_model:build", "-o", "from_module.h5", cwd=work)
    assert status == 0, err
    status, _, err, _ = run_exporter("good.pt", "-o", "from_file.h5", cwd=work)
    assert status == 0, err
    with h5py.File(work / "from_module.h5") as a, h5py.File(work / "from_file.h5") as b:
        assert sorted(a["decoder"]) == sorted(b["decoder"])
        assert all((a["decoder"][k][()] == b["decoder"][k][()]).all() for k in a["decoder"])


def test_a_factory_that_fails_is_one_line(work):
    (work / "broken_model.py").write_text("def build():\n    raise ValueError('no weights here\\nsecond line')\n")
    expect_refused(work, ["--module", "broken_model:build", "-o", "out.h5"], "broken_model:build",
                   "ValueError: no weights here")


def test_a_lightning_checkpoint_with_floats_and_shared_storages_is_exported_exactly(work):
    # Floats (the optimizer's lr), int keys, views at offsets of one storage:
    # plain values that torch 1.13's weights_only loader cannot read all of.
    model = build_decoder()
    optimizer = torch.optim.Adam(model.parameters(), lr=0.25)
    model.finallayer.weight.sum().backward()
    optimizer.step()
    state = model.state_dict()
    flat = torch.arange(100.0)
    shared = {"decoder." + k: v for k, v in state.items()}
    shared["decoder.finallayer.bias"] = flat[7:12]  # a view at an offset
    state["finallayer.bias"] = flat[7:12].clone()
    torch.save({"state_dict": shared, "epoch": 3, "pytorch-lightning_version": "1.9.0",
                "optimizer_states": [optimizer.state_dict()], "views": [flat[::3], flat.view(10, 10).t()]},
               work / "pl.ckpt")
    torch.save(state, work / "same.pt")
    status, _, err, _ = run_exporter("--source", "actor", "pl.ckpt", "-o", "pl.h5", cwd=work)
    assert status == 0, err
    status, _, err, _ = run_exporter("same.pt", "-o", "same.h5", cwd=work)
    assert status == 0, err
    with h5py.File(work / "pl.h5") as a, h5py.File(work / "same.h5") as b:
        assert sorted(a["decoder"]) == sorted(b["decoder"])
        for k in a["decoder"]:
            assert (a["decoder"][k][()] == b["decoder"][k][()]).all(), k
        assert list(a["decoder"]["finallayer.bias"][()]) == [7, 8, 9, 10, 11]


# ---- damaged and foreign files -----------------------------------------------

def test_a_truncated_checkpoint_is_refused(work):
    data = (work / "good.pt").read_bytes()
    (work / "cut.pt").write_bytes(data[:len(data) // 2])
    expect_refused(work, ["cut.pt", "-o", "out.h5"], "cut.pt", "not a zip archive")


def test_a_file_that_is_no_zip_is_refused(work):
    (work / "text.pt").write_text("weights? no\n")
    expect_refused(work, ["text.pt", "-o", "out.h5"], "text.pt", "not a zip archive")


@pytest.mark.parametrize("path, problem", [("missing.pt", "cannot read: No such file or directory"),
                                           (".", "not a regular file")])
def test_a_checkpoint_that_is_no_file_is_refused(work, path, problem):
    expect_refused(work, [path, "-o", "out.h5"], path, problem)


def rewrite_pickle(src, dst, edit):
    """A copy of the checkpoint `src` whose data.pkl is edit(data.pkl)."""
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dst, "w", zipfile.ZIP_STORED) as out:
        for info in z.infolist():
            data = z.read(info.filename)
            out.writestr(info.filename, edit(data) if info.filename.endswith("/data.pkl") else data)


def test_a_storage_declaring_more_than_its_record_is_refused(work):
    # torch 1.13 believes the count: the tensor would read a GB past its 20-byte record.
    torch.save({"finallayer.weight": torch.zeros(1, 5)}, work / "small.pt")
    # The storage count (BININT1 5) and the size (5) become 10**9 (BININT).
    big = b"J" + (10**9).to_bytes(4, "little")

    def edit(data):
        count = data.index(b"X\x03\x00\x00\x00cpu")
        return data.replace(data[count:], data[count:].replace(b"K\x05", big), 1)
    rewrite_pickle(work / "small.pt", work / "huge.pt", edit)
    expect_refused(work, ["huge.pt", "-o", "out.h5"], "huge.pt", "declares 1000000000 elements",
                   "its record holds 20 bytes")


def test_a_tensor_past_the_end_of_its_storage_is_refused(work):
    torch.save({"finallayer.weight": torch.zeros(1, 5)}, work / "small.pt")

    def edit(data):  # the tensor's size (5,) becomes (500,), its storage stays 5 elements
        at = data.index(b"Q")  # BINPERSID: the storage; offset, size and stride follow
        return data[:at] + data[at:].replace(b"K\x05", b"M\xf4\x01", 1)
    rewrite_pickle(work / "small.pt", work / "past.pt", edit)
    expect_refused(work, ["past.pt", "-o", "out.h5"], "past.pt", "reaches element", "which has 5")


def test_a_compressed_member_is_refused(work):
    deflated = zipfile.ZipFile(work / "deflated.pt", "w", zipfile.ZIP_DEFLATED)
    with zipfile.ZipFile(work / "good.pt") as z, deflated as out:
        for info in z.infolist():
            out.writestr(info.filename, z.read(info.filename))
    expect_refused(work, ["deflated.pt", "-o", "out.h5"], "deflated.pt", "is compressed")


@pytest.mark.parametrize("obj, words", [
    ([torch.zeros(3)], ["holds a list, not a state_dict"]),
    ({"finallayer.weight": torch.zeros(5, 8), "epoch": 3}, ["epoch is not a tensor (a int)"]),
    ({"finallayer.weight": torch.zeros(5, 8)}, ["no seqTransDecoder.layers.0.linear1.weight"]),
    ({"finallayer.weight": torch.zeros(5, 8, dtype=torch.int64)}, ["torch.int64 tensor"]),
])
def test_a_checkpoint_without_a_decoder_is_one_line(work, obj, words):
    torch.save(obj, work / "odd.pt")
    expect_refused(work, ["odd.pt", "-o", "out.h5"], "odd.pt", *words)


# ---- outputs it must not write -----------------------------------------------

def test_an_existing_output_is_kept_without_force(work):
    (work / "out.h5").write_bytes(b"keep me")
    expect_refused(work, ["good.pt", "-o", "out.h5"], "out.h5", "output exists (use --force to overwrite)")
    assert (work / "out.h5").read_bytes() == b"keep me"
    status, _, err, _ = run_exporter("good.pt", "-o", "out.h5", "--force", cwd=work)
    assert status == 0, err
    with h5py.File(work / "out.h5") as f:
        assert "finallayer.weight" in f["decoder"]
    assert leftovers(work) == ["good.pt", "out.h5"]
    umask = os.umask(0)
    os.umask(umask)
    assert os.stat(work / "out.h5").st_mode & 0o777 == 0o666 & ~umask  # as a file opened for writing


@pytest.mark.parametrize("force", [[], ["--force"]])
@pytest.mark.parametrize("output", ["good.pt", "./good.pt", "symlink.pt", "hardlink.pt", "dirlink/good.pt"])
def test_the_checkpoint_is_never_the_output(work, output, force):
    os.symlink("good.pt", work / "symlink.pt")
    os.link(work / "good.pt", work / "hardlink.pt")
    os.symlink(".", work / "dirlink")
    before = (work / "good.pt").read_bytes()
    expect_refused(work, ["good.pt", "-o", output, *force], output, "is the input good.pt")
    assert (work / "good.pt").read_bytes() == before
    assert os.path.islink(work / "symlink.pt")


def test_an_output_that_cannot_be_written_leaves_nothing(work):
    expect_refused(work, ["good.pt", "-o", "no/such/dir/out.h5"], "no/such/dir/out.h5", "cannot write in")
    os.mkdir(work / "out.h5")
    expect_refused(work, ["good.pt", "-o", "out.h5", "--force"], "out.h5", "is a directory")


# ---- the command line ----------------------------------------------------------

@pytest.mark.parametrize("args", [[], ["good.pt"], ["good.pt", "--module", "m:f", "-o", "x.h5"], ["--nhead", "x"]])
def test_bad_arguments_are_one_line(work, args):
    status, out, err, _ = run_exporter(*args, cwd=work)
    assert status == 2 and out == ""
    assert len(err.splitlines()) == 1 and err.startswith("export_model.py: ") and "(--help)" in err
    assert leftovers(work) == ["good.pt"]


def test_help_says_the_rules():
    status, out, err, _ = run_exporter("--help")
    assert status == 0 and err == ""
    for word in ("--force", "--module", "weights_only=True", "state_dict()"):
        assert word in out
