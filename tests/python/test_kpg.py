"""kpe.kpg against `kpe kpg prompts` and `kpe kpg eval`."""
import json

import numpy as np
import pytest

import kpe
from conftest import DEVICES


def test_prompts_equal_cli(cli):
    assert cli("kpg", "prompts").splitlines() == kpe.kpg.prompts()
    assert cli("kpg", "prompts", "--seed", 7, "--pairs", 3, "--wording", "fixed").splitlines() == \
        kpe.kpg.prompts(seed=7, pairs=3, wording="fixed")


def test_parse_reads_back_every_generated_prompt():
    catalog = kpe.catalog()
    lines = kpe.kpg.prompts(pairs=20)
    categories = set()
    for line in lines:
        p = kpe.kpg.parse(line)
        categories.add(p["category"])
        first = catalog[p["first"]["column"]]
        assert p["first"]["phrase"] == first["id"]
        assert p["first"]["text"] == first["positive" if p["first"]["sign"] > 0 else "negative"]
        assert (p["second"] is not None) == (p["category"] in ("sequence", "simultaneous"))
    assert categories == {"single", "repeat", "flip", "sequence", "simultaneous"}


@pytest.mark.parametrize("device", DEVICES)
def test_evaluate_equals_cli(cli, tmp_path, device):
    cli("sample", "-o", tmp_path / "sample.h5", "--sequences", 40, "--seed", 5)
    corpus = kpe.read_corpus(str(tmp_path / "sample.h5"))
    lines = kpe.kpg.prompts(pairs=10)
    rng = np.random.default_rng(0)
    prompts = [lines[i] for i in rng.choice(len(lines), size=40, replace=False)]
    names = [f"rep{n % 2}/{n}" for n in range(40)]
    kpe.write_corpus(str(tmp_path / "motions.h5"), corpus["joints"], corpus["offsets"], names, texts=prompts)
    cli("kpg", "eval", "--motions", tmp_path / "motions.h5", "-o", tmp_path / "report.json", "--device", device,
        "--quiet")
    expected = json.loads((tmp_path / "report.json").read_text())
    report = kpe.kpg.evaluate(corpus["joints"], prompts, offsets=corpus["offsets"], names=names, device=device)
    assert report == expected
    assert report["evaluated"] == 40 and "replications" in report
    # A list of arrays is the same motions.
    motions = [corpus["joints"][a:b] for a, b in zip(corpus["offsets"][:-1], corpus["offsets"][1:])]
    assert kpe.kpg.evaluate(motions, prompts, names=names, device=device) == expected
    # The criteria as `kpe kpg eval --criterion ... --min-amplitude ...`.
    cli("kpg", "eval", "--motions", tmp_path / "motions.h5", "-o", tmp_path / "adaptive.json", "--device", device,
        "--quiet", "--criterion", "adaptive", "--min-amplitude", "pp=0.05", "--min-amplitude", "lap=0.2")
    expected = json.loads((tmp_path / "adaptive.json").read_text())
    assert expected["criterion"] == "adaptive"
    assert kpe.kpg.evaluate(motions, prompts, names=names, device=device, criterion="adaptive",
                            min_amplitude={"pp": 0.05, "lap": 0.2}) == expected


def test_evaluate_refuses_a_prompt_per_motion_mismatch_and_bad_prompts():
    motion = np.zeros((10, 17, 3), np.float32) + np.arange(17, dtype=np.float32)[None, :, None]
    with pytest.raises(kpe.InputError, match="1 prompts for 2 motions"):
        kpe.kpg.evaluate([motion, motion], ["left wrist moves upwards"])
    with pytest.raises(kpe.InputError, match=r"^kpe\.kpg\.evaluate: sequence '0': not a KPG prompt: 'dance'$"):
        kpe.kpg.evaluate([motion], ["dance"])
    with pytest.raises(kpe.Error, match=r"^kpe\.kpg\.evaluate: --criterion 'size': not a criterion"):
        kpe.kpg.evaluate([motion], ["left wrist moves upwards"], criterion="size")
    with pytest.raises(kpe.Error, match=r"^kpe\.kpg\.evaluate: --min-amplitude 'xx=1': 'xx' is not a phrase type"):
        kpe.kpg.evaluate([motion], ["left wrist moves upwards"], min_amplitude={"xx": 1})


def test_evaluate_takes_a_rate_per_motion(cli, tmp_path):
    # Motions of two generators at 20 and 60 fps in one call: the report of
    # `kpe kpg eval` on a corpus whose /fps holds the same rates.
    cli("sample", "-o", tmp_path / "sample.h5", "--sequences", 6, "--seed", 9)
    corpus = kpe.read_corpus(str(tmp_path / "sample.h5"))
    prompts = kpe.kpg.prompts()[:6]
    rates = [20.0, 60.0] * 3
    kpe.write_corpus(str(tmp_path / "motions.h5"), corpus["joints"], corpus["offsets"], texts=prompts,
                     sequence_fps=rates)
    cli("kpg", "eval", "--motions", tmp_path / "motions.h5", "-o", tmp_path / "report.json", "--device", "cpu",
        "--quiet")
    expected = json.loads((tmp_path / "report.json").read_text())
    report = kpe.kpg.evaluate(corpus["joints"], prompts, offsets=corpus["offsets"], fps=rates)
    assert report == expected
