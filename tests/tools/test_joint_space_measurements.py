"""bench/joint_space_measurements.py's pieces against closed forms: the
baselines (linear interpolation of a ramp is the ramp; the nearest known frame
by hand), kpe's seams (a decoded motion off by a linear drift is joined back to
the input exactly), the way back to 30 fps, the masks (counts, pairs, seeds),
the KPG rule's runs, the edits (spans, distinct clips, phrases the clip does
not show, computed again here), the input checks' one-line messages, and the
PyTorch pipeline's plumbing (networks that pass the representation through
give back the clip's even frames within 1e-5 m). (CTest: 77 without torch,
h5py, pytest; PYTHONPATH names the built module.)"""
import os
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch")
h5py = pytest.importorskip("h5py")
import kpe  # noqa: E402  (registered only where the module is built: a broken one must fail, not skip)

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
import joint_space_edits as edits  # noqa: E402
import joint_space_inputs as inputs  # noqa: E402
import joint_space_motion as motion  # noqa: E402
import joint_space_torch as pipeline  # noqa: E402


def ramp(frames, rng):
    start, slope = rng.normal(size=(1, 17, 3)), rng.normal(size=(1, 17, 3))
    return (start + slope * np.arange(frames)[:, None, None]).astype(np.float64)


def test_linear_fill_of_a_ramp_is_the_ramp_and_ends_copy_the_nearest_known():
    rng = np.random.default_rng(1)
    joints = ramp(40, rng)
    masked = np.zeros(40, bool)
    masked[[0, 1, 5, 6, 7, 20, 38, 39]] = True
    out = motion.fill_linear(joints, masked)
    inner = masked.copy()
    inner[[0, 1, 38, 39]] = False
    np.testing.assert_allclose(out[inner], joints[inner], atol=1e-12)
    np.testing.assert_array_equal(out[[0, 1]], joints[[2, 2]])
    np.testing.assert_array_equal(out[[38, 39]], joints[[37, 37]])
    np.testing.assert_array_equal(out[~masked], joints[~masked])


def test_nearest_known_frame_by_hand():
    joints = np.arange(8, dtype=np.float64)[:, None, None] * np.ones((1, 17, 3))
    masked = np.array([1, 0, 1, 1, 0, 1, 1, 1], bool)  # known: 1, 4
    out = motion.fill_nearest(joints, masked)
    np.testing.assert_array_equal(out[:, 0, 0], [1, 1, 1, 4, 4, 4, 4, 4])  # frame 2: 1 is nearer than 4


def test_seams_join_a_drifting_decode_back_to_the_input():
    rng = np.random.default_rng(2)
    given = rng.normal(size=(30, 17, 3))
    masked = np.zeros(30, bool)
    masked[8:15] = masked[0:3] = masked[27:] = True
    drift = ramp(30, rng) * 0.01
    out = motion.join_seams(given + drift, given, masked)  # residual -drift, linear inside each gap
    np.testing.assert_allclose(out[masked[:] & (np.arange(30) > 3) & (np.arange(30) < 26)],
                               given[masked & (np.arange(30) > 3) & (np.arange(30) < 26)], atol=1e-12)
    np.testing.assert_array_equal(out[~masked], given[~masked])
    # At the ends the one bounding frame's residual: decoded - drift at frame 3 (and 26).
    np.testing.assert_allclose(out[0:3], given[0:3] + drift[0:3] - drift[3], atol=1e-12)


def test_back_to_30_fps_halfway_and_the_last_odd_frame_held():
    model = np.arange(4, dtype=np.float32)[:, None, None] * np.ones((1, 17, 3), np.float32)
    np.testing.assert_array_equal(motion.to_30fps(model, 8)[:, 0, 0], [0, 0.5, 1, 1.5, 2, 2.5, 3, 3])
    np.testing.assert_array_equal(motion.to_30fps(model, 7)[:, 0, 0], [0, 0.5, 1, 1.5, 2, 2.5, 3])


def test_masks_cover_half_the_model_frames_in_pairs_and_repeat_with_the_seed():
    lengths = [7, 8, 2, 61]
    masks = motion.random_masks(lengths, 0.5, 3)
    for frames, m in zip(lengths, masks):
        model_frames = (frames + 1) // 2
        assert len(m) == frames
        assert m[::2].sum() == min(round(0.5 * model_frames), model_frames - 1)
        np.testing.assert_array_equal(m[1::2], m[::2][: frames // 2])
        assert not m.all()
    assert all(np.array_equal(a, b) for a, b in zip(masks, motion.random_masks(lengths, 0.5, 3)))
    assert not all(np.array_equal(a, b) for a, b in zip(masks, motion.random_masks(lengths, 0.5, 4)))


def test_longest_run():
    assert motion.longest_run(np.array([1, 1, 0, 1, 1, 1, -1]), 1) == 3
    assert motion.longest_run(np.array([0, 0]), -1) == 0


def synthetic_corpus(path, count=6, frames=90):
    rng = np.random.default_rng(0)
    parts = []
    for n in range(count):
        body = rng.normal(0.0, 0.3, (1, 17, 3))
        body[0, 1], body[0, 2] = [-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]  # hips apart: a facing
        wave = np.sin(np.arange(frames) / (4.0 + n))[:, None, None] * rng.normal(0.0, 0.2, (1, 17, 3))
        parts.append((body + wave + [0.0, 0.0, 1.0]).astype(np.float32))
    offsets = np.arange(count + 1, dtype=np.int64) * frames
    kpe.write_corpus(str(path), np.concatenate(parts), offsets, [f"dataset-2/clip_{10 * (n + 1):03d}" for n in
                                                                 range(count)])
    return kpe.read_corpus(str(path))


def test_edits_are_reproducible_spans_on_distinct_clips_with_phrases_not_shown(tmp_path):
    clips = motion.Clips(synthetic_corpus(tmp_path / "c.h5"))
    chosen = edits.choose(clips, 5, 7)
    assert [e.argument() for e in chosen] == [e.argument() for e in edits.choose(clips, 5, 7)]
    assert len({e.clip for e in chosen}) == 5
    for e in chosen:
        assert edits.SPAN_FRAMES[0] <= e.last - e.first + 1 <= edits.SPAN_FRAMES[1]
        assert 0 < e.first and e.last < len(clips.clip(e.clip)) - 1
        column = clips.kp[clips.offsets[e.clip] + e.first:clips.offsets[e.clip] + e.last + 1, e.column]
        runs = np.diff(np.flatnonzero(np.diff(np.concatenate(([0], column == e.value, [0])).astype(int))))[::2]
        assert (runs.max() if len(runs) else 0) < edits.MIN_RUN
        assert kpe.catalog()[e.column]["id"] == e.phrase and clips.available[e.column]
    with pytest.raises(ValueError):
        edits.choose(clips, 7, 7)


class PassThrough:
    """Networks whose latent is the input itself: the pipeline's plumbing alone."""

    def encode_motion(self, features, valid):
        return features

    def decode_motion(self, z_m, z_p, valid):
        return z_m

    def encode_kp(self, kp, valid):
        return kp

    def decode_kp(self, z_m, z_p, valid):
        return z_p

    def interpolate(self, features, kp, kept, valid):
        return features


def test_pipeline_plumbing_gives_back_the_even_frames(tmp_path):
    clips = motion.Clips(synthetic_corpus(tmp_path / "c.h5", frames=75))
    out = pipeline.run(PassThrough(), clips, "motion", batch=4)
    kp = pipeline.run(PassThrough(), clips, "kp", batch=4)
    for n in range(len(clips)):
        np.testing.assert_allclose(out[n][::2], clips.clip(n)[::2], atol=1e-5)
        np.testing.assert_array_equal(kp[n][::2], clips.clip_kp(n)[::2])
    masks = motion.random_masks(np.diff(clips.offsets), 0.5, 0)
    filled = pipeline.run(PassThrough(), clips, "interpolate", masks, batch=4)
    for n in range(len(clips)):
        np.testing.assert_array_equal(filled[n][~masks[n]], clips.clip(n)[~masks[n]])
        assert np.isfinite(filled[n]).all()


def test_given_kp_keeps_known_frames_and_edits():
    kp30 = np.ones((9, 392), np.int8)
    masked = np.array([0, 0, 1, 1, 0, 0, 1, 1, 0], bool)
    kp, kept = pipeline.given_kp(kp30, masked, [(5, -1, 2, 4)])
    assert kp.shape == (5, 392)
    np.testing.assert_array_equal(kept[:, 0], [True, False, True, False, True])
    np.testing.assert_array_equal(kp[:, 0], [1, 0, 1, 0, 1])
    np.testing.assert_array_equal(kp[:, 5], [1, -1, -1, 0, 1])  # model frames 1, 2: 30 fps frames 2, 4
    np.testing.assert_array_equal(kept[:, 5], [True, True, True, False, True])


def model_file(path, drop=None, skeleton="kp15"):
    with h5py.File(path, "w") as f:
        for group, (architecture, dim_name, dim) in inputs.NETWORKS.items():
            if group == drop:
                continue
            g = f.create_group(group)
            g.attrs.update({"architecture": architecture, dim_name: dim, "d_model": 16, "nhead": 2, "num_layers": 1,
                            "dim_feedforward": 32, "activation": "gelu", "norm_first": 0, "layer_norm_eps": 1e-5})
        f["mean"], f["std"] = np.zeros(51, np.float32), np.ones(51, np.float32)
        f.attrs.update(inputs.ROOT_ATTRIBUTES)
        f.attrs["skeleton"] = skeleton


def test_model_check_names_the_file_and_the_missing_network(tmp_path):
    good = tmp_path / "m.h5"
    model_file(good)
    assert inputs.check_model(str(good), "kp15")["d_model"] == 16
    bad = tmp_path / "bad.h5"
    model_file(bad, drop="kp_decoder")
    with pytest.raises(inputs.InputProblem, match=r"^.*bad\.h5: /kp_decoder: missing"):
        inputs.check_model(str(bad), "kp15")
    with pytest.raises(inputs.InputProblem, match=r"attribute skeleton"):
        inputs.check_model(str(good), "smpl")


def test_split_check():
    test = [f"dataset-2/dataset-2_walk_normal_{10 * k:03d}" for k in range(1, 4)]
    inputs.check_split("t.h5", test, "tr.h5", ["dataset-2/dataset-2_walk_normal_011"], expected=3)
    with pytest.raises(inputs.InputProblem, match=r"^t\.h5: /names: 'dataset-1/x_010' is not a test-split file"):
        inputs.check_split("t.h5", test[:2] + ["dataset-1/x_010"], None, None, expected=3)
    with pytest.raises(inputs.InputProblem, match=r"3 sequences, the test split has 262"):
        inputs.check_split("t.h5", test, None, None)
    with pytest.raises(inputs.InputProblem, match=r"^tr\.h5: /names: '.*_020' is a test-split file"):
        inputs.check_split("t.h5", test, "tr.h5", [test[1]], expected=3)


def test_kp_check_counts_the_cells_that_differ(tmp_path):
    corpus = synthetic_corpus(tmp_path / "c.h5", count=2, frames=40)
    path = tmp_path / "kp.h5"
    clips = motion.Clips(corpus)
    kp = clips.kp.copy()
    kp[3, 0] = 1 - kp[3, 0]
    with h5py.File(path, "w") as f:
        f["kp"], f["offsets"] = kp, clips.offsets
        f.create_dataset("names", data=np.array(clips.names, dtype=object), dtype=h5py.string_dtype())
        f.attrs["profile"], f.attrs["skeleton"] = "paper", corpus["skeleton"]
    with pytest.raises(inputs.InputProblem, match=r"kp\.h5: /kp: 1 cells differ"):
        inputs.check_kp(str(path), "c.h5", clips.names, clips.offsets, corpus["skeleton"], clips.kp)


def test_mpjpe_of_a_shifted_motion_is_the_shift_and_root_relative_zero():
    rng = np.random.default_rng(3)
    truth = rng.normal(size=(10, 17, 3))
    present = np.ones(17, bool)
    present[15:] = False
    frames = np.arange(10) % 3 == 0
    total, count = motion.mpjpe_sums(truth + [0.3, 0.4, 0.0], truth, frames, present)
    assert count == 4 * 15 and abs(total / count - 0.5) < 1e-12
    total, _ = motion.mpjpe_sums(truth + [0.3, 0.4, 0.0], truth, frames, present, root_relative=True)
    assert abs(total) < 1e-12
