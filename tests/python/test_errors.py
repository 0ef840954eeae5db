"""Engine errors reach Python as kpe.Error subclasses with the engine's
one-line message."""
import numpy as np
import pytest

import kpe
from conftest import ragged


def test_the_classes_and_their_builtin_bases():
    assert issubclass(kpe.Error, Exception)
    for cls, builtin in [(kpe.InputError, ValueError), (kpe.UsageError, ValueError), (kpe.OutputError, OSError),
                         (kpe.DeviceError, RuntimeError)]:
        assert issubclass(cls, kpe.Error) and issubclass(cls, builtin)


def test_non_finite_coordinate_names_sequence_frame_and_joint():
    joints, offsets = ragged(np.random.default_rng(1), [20, 30], 17)
    joints[20 + 7, 4, 1] = np.nan
    with pytest.raises(kpe.InputError) as e:
        kpe.extract(joints, offsets=offsets)
    assert str(e.value) == "kpe.extract: sequence '1' frame 7 joint 4: non-finite coordinate"
    # The conforming path finds it too (smpl joint 4 is a KP joint or not: the check is on the source).
    smpl, smpl_offsets = ragged(np.random.default_rng(1), [20, 30], 24)
    smpl[3, 23, 0] = np.inf
    with pytest.raises(kpe.InputError, match=r"^kpe\.extract: sequence '0' frame 3 joint 23: non-finite coordinate$"):
        kpe.extract(smpl, offsets=smpl_offsets, skeleton="smpl", fps=60.0)


@pytest.mark.parametrize("call, cls, message", [
    (lambda j: kpe.extract(j[:, :, :2]), kpe.InputError,
     "kpe.extract: joints must have shape [frames, joints, 3], not [10, 17, 2]"),
    (lambda j: kpe.extract(j, skeleton="smpl"), kpe.InputError, None),
    (lambda j: kpe.extract(j[:1]), kpe.InputError,
     "kpe.extract: sequence '0' has 1 frame (at least 2 needed)"),
    (lambda j: kpe.extract(j, offsets=[0, 4, 9]), kpe.InputError, None),
    (lambda j: kpe.extract(j, skeleton="nobody"), kpe.InputError, None),
    (lambda j: kpe.extract(j, units="furlong"), kpe.InputError,
     "kpe.extract: units: unknown units 'furlong' (expected m, cm, mm or in)"),
    (lambda j: kpe.extract(j, fps=0.0), kpe.InputError, "kpe.extract: fps must be a positive number, not 0"),
    (lambda j: kpe.extract([j, j], fps=[30.0, float("nan")]), kpe.InputError,
     "kpe.extract: fps[1] must be a positive number, not nan"),
    (lambda j: kpe.extract(j, offsets=[0, 5, 10], fps=[30.0, 20.0, 60.0]), kpe.InputError,
     "kpe.extract: fps has 3 rates for 2 sequences (one number, or one per sequence)"),
    (lambda j: kpe.extract(j, fps="fast"), kpe.InputError,
     "kpe.extract: fps must be a number or a sequence of numbers, one per sequence"),
    (lambda j: kpe.extract(j[None], lengths=[11]), kpe.InputError,
     "kpe.extract: lengths[0] is 11, not 1 to the 10 frames of the padded batch"),
    (lambda j: kpe.extract(j[None], lengths=[10.0]), kpe.InputError, "kpe.extract: lengths must be integers, not float64"),
    (lambda j: kpe.extract(j[None], lengths=[10, 10]), kpe.InputError,
     "kpe.extract: lengths must have shape [1], one per sequence of joints [1, 10, 17, 3], not [2]"),
    (lambda j: kpe.extract(j[None]), kpe.InputError,
     "kpe.extract: joints [1, 10, 17, 3] is a padded batch: lengths must give each sequence's frames"),
    (lambda j: kpe.extract(j, lengths=[10]), kpe.InputError,
     "kpe.extract: joints with lengths must have shape [batch, frames, joints, 3], not [10, 17, 3]"),
    (lambda j: kpe.extract(j[None], lengths=[10], offsets=[0, 10]), kpe.InputError,
     "kpe.extract: offsets or lengths, not both"),
    (lambda j: kpe.extract(j, profile="mine"), kpe.UsageError, None),
    (lambda j: kpe.extract(j, threshold=-1.0), kpe.UsageError, None),
    (lambda j: kpe.extract(j, device="tpu"), kpe.UsageError,
     "unknown device 'tpu' (expected cpu, vulkan, vulkan:N or auto)"),
    (lambda j: kpe.extract("not motion"), kpe.InputError, None),
    (lambda j: kpe.kpg.parse("the person flies"), kpe.InputError, "not a KPG prompt: 'the person flies'"),
    (lambda j: kpe.describe(np.zeros((5, 3), np.int8), criterion="sign"), kpe.InputError, None),
    (lambda j: kpe.read_corpus("/nonexistent/corpus.h5"), kpe.InputError, None),
])
def test_each_bad_input_raises_its_class(call, cls, message):
    joints, _ = ragged(np.random.default_rng(2), [10], 17)
    with pytest.raises(cls) as e:
        call(joints)
    text = str(e.value)
    assert text and "\n" not in text
    if message is not None:
        assert text == message


def test_existing_output_is_kept_without_force(tmp_path):
    joints, _ = ragged(np.random.default_rng(3), [10], 17)
    path = tmp_path / "corpus.h5"
    kpe.write_corpus(str(path), joints)
    before = path.read_bytes()
    with pytest.raises(kpe.OutputError, match="corpus.h5"):
        kpe.write_corpus(str(path), joints * 2)
    assert path.read_bytes() == before
    kpe.write_corpus(str(path), joints * 2, force=True)
    assert np.array_equal(kpe.read_corpus(str(path))["joints"], joints * 2)


def test_messages_match_the_cli(cli, tmp_path):
    # The same engine check, the same words: only the context differs.
    import subprocess
    import os
    joints, offsets = ragged(np.random.default_rng(4), [20, 30], 17)
    joints[25, 2, 0] = np.nan
    kpe.write_corpus(str(tmp_path / "c.h5"), joints, offsets, names=["a", "b"])
    done = subprocess.run([os.environ["KPE_CLI"], "extract", str(tmp_path / "c.h5"), "-o", str(tmp_path / "kp.h5"),
                           "--device", "cpu", "--quiet"], capture_output=True, text=True)
    assert done.returncode != 0
    assert f"{tmp_path / 'c.h5'}: sequence 'b' frame 5 joint 2: non-finite coordinate" in done.stderr
    with pytest.raises(kpe.InputError) as e:
        kpe.extract(joints, offsets=offsets)
    assert str(e.value) == "kpe.extract: sequence '1' frame 5 joint 2: non-finite coordinate"
