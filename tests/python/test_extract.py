"""kpe.extract against `kpe extract` byte for byte, ragged batches, the
zero-copy promises."""
import tracemalloc

import numpy as np
import pytest

import kpe
from conftest import DEVICES, ragged, smooth_motion


def cli_kp(cli, h5py, tmp_path, device, indicators=False):
    args = ["extract", tmp_path / "corpus.h5", "-o", tmp_path / "kp.h5", "--device", device, "--quiet", "--force"]
    cli(*args, *(["--indicators"] if indicators else []))
    with h5py.File(tmp_path / "kp.h5", "r") as f:
        return f["kp"][...], (f["indicators"][...] if indicators else None)


@pytest.mark.parametrize("device", DEVICES)
def test_conformed_batch_equals_cli(cli, h5py, tmp_path, device):
    # SMPL joints in centimetres, y up, 20 fps: skeleton mapping, units, axes
    # and resampling all take part.
    joints, offsets = ragged(np.random.default_rng(1), [40, 2 + 1, 97, 300, 61], 24, scale=100.0)
    kpe.write_corpus(tmp_path / "corpus.h5", joints, offsets, skeleton="smpl", fps=20.0, up_axis="y", units="cm")
    expected, expected_indicators = cli_kp(cli, h5py, tmp_path, device, indicators=True)
    kp, indicators = kpe.extract(joints, offsets=offsets, skeleton="smpl", fps=20.0, up_axis="y", units="cm",
                                 device=device, indicators=True)
    assert kp.dtype == np.int8 and kp.shape == expected.shape
    assert kp.tobytes() == expected.tobytes()
    assert indicators.tobytes() == expected_indicators.tobytes()


@pytest.mark.parametrize("device", DEVICES)
def test_sampled_kp_form_corpus_equals_cli(cli, h5py, tmp_path, device):
    cli("sample", "-o", tmp_path / "corpus.h5", "--sequences", 24, "--seed", 3)
    corpus = kpe.read_corpus(str(tmp_path / "corpus.h5"))
    assert corpus["skeleton"] == "kp17" and corpus["fps"] == 30.0
    expected, _ = cli_kp(cli, h5py, tmp_path, device)
    kp = kpe.extract(corpus["joints"], offsets=corpus["offsets"], device=device)
    assert kp.tobytes() == expected.tobytes()


def test_official_profile_and_threshold_equal_cli(cli, h5py, tmp_path):
    joints, offsets = ragged(np.random.default_rng(2), [50, 80], 17)
    kpe.write_corpus(tmp_path / "corpus.h5", joints, offsets)
    cli("extract", tmp_path / "corpus.h5", "-o", tmp_path / "kp.h5", "--device", "cpu", "--quiet",
        "--profile", "official", "--threshold", "0.01")
    with h5py.File(tmp_path / "kp.h5", "r") as f:
        expected = f["kp"][...]
    kp = kpe.extract(joints, offsets=offsets, profile="official", threshold=0.01)
    assert kp.tobytes() == expected.tobytes()


def test_ragged_batch_equals_its_sequences_one_by_one():
    lengths = [2, 31, 120, 7]
    joints, offsets = ragged(np.random.default_rng(4), lengths, 22)
    kw = dict(skeleton="humanml3d", fps=20.0, up_axis="y")
    batch = kpe.extract(joints, offsets=offsets, **kw)
    pieces = [kpe.extract(joints[offsets[n]:offsets[n + 1]], **kw) for n in range(len(lengths))]
    assert batch.tobytes() == np.concatenate(pieces).tobytes()
    as_list = kpe.extract([joints[offsets[n]:offsets[n + 1]] for n in range(len(lengths))], **kw)
    assert as_list.tobytes() == batch.tobytes()
    # Resampled to 30 fps: each sequence's own length.
    assert batch.shape[0] == sum(int(np.floor((t - 1) * 1.5 + 1e-6)) + 1 for t in lengths)


def test_other_dtypes_and_layouts_are_converted():
    joints, offsets = ragged(np.random.default_rng(5), [60, 45], 17)
    kp = kpe.extract(joints, offsets=offsets)
    assert kpe.extract(joints.astype(np.float64), offsets=offsets).tobytes() == kp.tobytes()
    fortran = np.asfortranarray(joints)
    assert not fortran.flags.c_contiguous
    assert kpe.extract(fortran, offsets=offsets.astype(np.int32)).tobytes() == kp.tobytes()
    strided = np.repeat(joints, 2, axis=0)[::2]
    assert kpe.extract(strided, offsets=list(offsets)).tobytes() == kp.tobytes()


def test_outputs_are_numpy_owned():
    joints, _ = ragged(np.random.default_rng(6), [40], 17)
    kp, indicators = kpe.extract(joints, indicators=True)
    for a in (kp, indicators):
        assert a.flags.owndata and a.base is None and a.flags.c_contiguous and a.flags.writeable
    assert indicators.dtype == np.float32 and indicators.shape == (40, 392)
    assert not np.shares_memory(kp, joints)


def traced_peak(f):
    tracemalloc.start()
    try:
        f()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_float32_input_is_read_in_place():
    # NumPy reports its allocations to tracemalloc: beyond the kp array the
    # call returns, a C-contiguous float32 batch costs no NumPy copy while a
    # float64 one is converted (a float32 copy of its size).
    joints, offsets = ragged(np.random.default_rng(7), [3000] * 4, 17)
    doubles = joints.astype(np.float64)
    kp_bytes = int(offsets[-1]) * 392
    in_place = traced_peak(lambda: kpe.extract(joints, offsets=offsets)) - kp_bytes
    converted = traced_peak(lambda: kpe.extract(doubles, offsets=offsets)) - kp_bytes
    assert in_place < joints.nbytes / 10
    assert converted >= joints.nbytes


def test_joint_availability_follows_the_skeleton():
    joints, _ = ragged(np.random.default_rng(8), [50], 24)
    kp = kpe.extract(joints, skeleton="smpl")
    mask = kpe.available("smpl")
    assert mask.dtype == np.bool_ and mask.shape == (392,) and not mask.all()
    assert not kp[:, ~mask].any()
    assert kpe.available("kp17").all()


@pytest.mark.parametrize("device", DEVICES)
def test_concurrent_calls_from_threads_give_the_sequential_results(device):
    # Loader threads call in parallel (the GIL is released); a kept Vulkan
    # extractor serves one call at a time.
    import threading
    batches = [ragged(np.random.default_rng(10 + k), [90, 45, 130], 24) for k in range(4)]
    kw = dict(skeleton="smpl", fps=60.0, device=device, threads=1)
    expected = [kpe.extract(j, offsets=o, **kw).tobytes() for j, o in batches]
    results = [None] * len(batches)

    def work(k):
        results[k] = kpe.extract(batches[k][0], offsets=batches[k][1], **kw).tobytes()
    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(batches))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == expected


# ---- mixed rates, KP offsets, padded batches, defaults ----------------------

@pytest.mark.parametrize("device", DEVICES)
def test_a_rate_per_sequence_equals_cli_on_a_corpus_with_fps(cli, h5py, tmp_path, device):
    lengths, rates = [90, 1102, 41, 60], [30.0, 120.0, 20.0, 30.0]
    joints, offsets = ragged(np.random.default_rng(11), lengths, 24)
    kpe.write_corpus(tmp_path / "corpus.h5", joints, offsets, skeleton="smpl", fps=30.0, sequence_fps=rates)
    cli("extract", tmp_path / "corpus.h5", "-o", tmp_path / "kp.h5", "--device", device, "--quiet")
    with h5py.File(tmp_path / "kp.h5", "r") as f:
        expected, expected_offsets = f["kp"][...], f["offsets"][...]
    c = kpe.read_corpus(str(tmp_path / "corpus.h5"))
    assert c["rates"].dtype == np.float64 and list(c["rates"]) == rates
    kp, kp_offsets = kpe.extract(c["joints"], offsets=c["offsets"], fps=c["rates"], device=device, return_offsets=True)
    assert kp.tobytes() == expected.tobytes()
    assert kp_offsets.dtype == np.int64 and list(kp_offsets) == list(expected_offsets)
    assert list(np.diff(kp_offsets)) == [90, 276, 61, 60]
    parts = [joints[offsets[n]:offsets[n + 1]] for n in range(len(lengths))]
    kp_list, list_offsets = kpe.extract(parts, fps=rates, device=device, return_offsets=True)
    assert kp_list.tobytes() == expected.tobytes() and list(list_offsets) == list(expected_offsets)


def test_read_corpus_rates_are_the_root_fps_without_per_sequence_rates(tmp_path):
    joints, offsets = ragged(np.random.default_rng(12), [20, 30, 25], 17)
    kpe.write_corpus(tmp_path / "c.h5", joints, offsets, fps=60.0)
    c = kpe.read_corpus(str(tmp_path / "c.h5"))
    assert c["sequence_fps"] is None and list(c["rates"]) == [60.0] * 3


def test_return_offsets_with_and_without_indicators():
    joints, offsets = ragged(np.random.default_rng(13), [40, 61], 17)
    kp, kp_offsets = kpe.extract(joints, offsets=offsets, fps=20.0, return_offsets=True)
    assert list(kp_offsets) == [0, 59, 59 + 91] and kp.shape == (150, 392)
    kp2, indicators, kp_offsets2 = kpe.extract(joints, offsets=offsets, fps=20.0, indicators=True, return_offsets=True)
    assert kp2.tobytes() == kp.tobytes() and indicators.shape == kp.shape and list(kp_offsets2) == list(kp_offsets)
    # A single array still gives kp alone, a number or one rate for it alike.
    one = kpe.extract(joints[:40], fps=20.0)
    assert isinstance(one, np.ndarray) and one.tobytes() == kpe.extract(joints[:40], fps=[20.0]).tobytes()
    assert one.tobytes() == kp[:59].tobytes()


def test_a_padded_batch_with_lengths_is_its_sequences():
    lengths = [31, 120, 7, 64]
    padded = np.stack([smooth_motion(np.random.default_rng(20 + b), 120, 22) for b in range(len(lengths))])
    padded[0, 31:] = np.nan  # padding is never read
    kw = dict(fps=[20.0, 20.0, 30.0, 60.0], up_axis="y")
    kp, kp_offsets = kpe.extract(padded, lengths=np.array(lengths, np.int32), return_offsets=True, **kw)
    expected, expected_offsets = kpe.extract([padded[b, :t] for b, t in enumerate(lengths)], return_offsets=True, **kw)
    assert kp.tobytes() == expected.tobytes() and list(kp_offsets) == list(expected_offsets)
    # Nothing padded: the batch is read where it lies, as a ragged one.
    full = padded[1:2].repeat(3, axis=0)
    flat = full.reshape(-1, 22, 3)
    assert kpe.extract(full, lengths=[120] * 3, fps=20.0).tobytes() == \
        kpe.extract(flat, offsets=[0, 120, 240, 360], fps=20.0).tobytes()


def test_the_skeleton_follows_the_joint_count_as_kpe_import_takes_arrays():
    for joints, name in [(15, "kp15"), (17, "kp17"), (22, "humanml3d"), (24, "smpl"), (52, "smplh"), (55, "smplx")]:
        motion = smooth_motion(np.random.default_rng(joints), 40, joints)
        assert kpe.extract(motion).tobytes() == kpe.extract(motion, skeleton=name).tobytes(), joints
    with pytest.raises(kpe.InputError) as e:
        kpe.extract(np.zeros((40, 23, 3), np.float32))
    assert str(e.value) == "kpe.extract: no skeleton has 23 joints (skeleton= names one)"


def test_the_defaults_are_those_of_the_cli():
    signature = kpe.extract.__doc__.splitlines()[0]
    assert "skeleton: Optional[str] = None" in signature and "device: str = 'auto'" in signature
