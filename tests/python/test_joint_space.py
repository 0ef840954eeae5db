"""kpe.conform and the joint space's motion representation
(kpe.motion_representation, kpe.joints_from_representation): the round trip
to the conformed joints within 1e-5 m, conformance against the closed-form
mapping (units, up axis, every other frame at 60 fps), canonicalisation of a
clip turned by a known yaw and moved, the KP-form identity on a real corpus
(../shared), and one-line errors."""
import os

import numpy as np
import pytest

import kpe
from conftest import ragged, smooth_motion

LEFT_HIP, RIGHT_HIP, HEAD = 1, 2, 10


def test_conform_is_the_closed_form_mapping():
    rng = np.random.default_rng(3)
    joints = smooth_motion(rng, 21, 17, scale=100.0)  # cm, y up, 60 fps
    c = kpe.conform(joints, skeleton="kp17", fps=60.0, up_axis="y", units="cm")
    expected = np.stack((joints[..., 0], -joints[..., 2], joints[..., 1]), -1)[::2] / 100.0
    assert c["joints"].shape == (11, 17, 3) and list(c["offsets"]) == [0, 11] and c["skeleton"] == "kp17"
    np.testing.assert_allclose(c["joints"], expected, atol=1e-6)
    # KP form at 30 fps is given back as it is; a kp15 skeleton's eyes are 0.
    kp_form = smooth_motion(rng, 9, 17)
    assert np.array_equal(kpe.conform(kp_form)["joints"], kp_form)
    fifteen = kpe.conform(smooth_motion(rng, 9, 15), skeleton="kp15")
    assert fifteen["skeleton"] == "kp15" and not fifteen["joints"][:, 15:].any()


def facing_clip(rng, frames):
    joints = smooth_motion(rng, frames, 17)
    joints[:, LEFT_HIP] = joints[:, 0] + [-0.1, 0.0, 0.0]  # hips across x: facing +y
    joints[:, RIGHT_HIP] = joints[:, 0] + [0.1, 0.0, 0.0]
    return joints


def test_round_trip_gives_the_even_conformed_frames():
    rng = np.random.default_rng(4)
    joints, offsets = ragged(rng, [31, 2, 60], 17)
    joints += np.array([20.0, -30.0, 0.0], np.float32)  # far from the origin
    r = kpe.motion_representation(joints, offsets)
    assert r["features"].dtype == np.float32 and r["features"].shape == (16 + 1 + 30, 51)
    assert list(r["offsets"]) == [0, 16, 17, 47] and r["rotation"].shape == (3,) and r["translation"].shape == (3, 3)
    back = kpe.joints_from_representation(r["features"], r["offsets"], r["rotation"], r["translation"])
    even = np.concatenate([joints[a:b:2] for a, b in zip(offsets[:-1], offsets[1:])])
    assert np.abs(back - even).max() <= 1e-5


def test_canonicalisation_of_a_turned_and_moved_clip():
    rng = np.random.default_rng(5)
    joints = facing_clip(rng, 25)
    r = kpe.motion_representation(joints)
    # Facing +y already: no rotation; the first pelvis is the translation (height kept).
    assert abs(np.remainder(r["rotation"][0] + np.pi, 2 * np.pi) - np.pi) < 1e-6
    np.testing.assert_allclose(r["translation"][0], [joints[0, 0, 0], joints[0, 0, 1], 0.0], atol=1e-6)
    np.testing.assert_allclose(r["features"][0, :3], [0.0, 0.0, joints[0, 0, 2]], atol=1e-6)
    yaw, shift = 2.3, np.array([-11.0, 4.5, 0.25])
    c, s = np.cos(yaw), np.sin(yaw)
    turned = joints.astype(np.float64) @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]]) + shift
    t = kpe.motion_representation(turned.astype(np.float32))
    lifted = r["features"].copy()
    lifted[:, 2] += shift[2]  # the pelvis height is kept, so it moves with the clip
    np.testing.assert_allclose(t["features"], lifted, atol=1e-5)
    assert abs(np.remainder(t["rotation"][0] + yaw + np.pi, 2 * np.pi) - np.pi) < 2e-5
    back = kpe.joints_from_representation(t["features"], t["offsets"], t["rotation"], t["translation"])
    assert np.abs(back - turned[::2]).max() <= 1e-5


def test_absent_joints_are_zero_both_ways():
    rng = np.random.default_rng(6)
    conformed = kpe.conform(smooth_motion(rng, 12, 15), skeleton="kp15")
    r = kpe.motion_representation(conformed["joints"], conformed["offsets"], skeleton="kp15")
    assert not r["features"][:, 45:].any()
    back = kpe.joints_from_representation(r["features"], r["offsets"], r["rotation"], r["translation"], skeleton="kp15")
    assert np.abs(back - conformed["joints"][::2]).max() <= 1e-5


def test_a_real_corpus_round_trips():
    folder = os.path.join(os.environ.get("KPE_SHARED_DIR", ""), "motion-samples", "bvh", "bandai-namco")
    cli = os.environ.get("KPE_CLI")
    if not os.path.isdir(folder) or not cli:
        pytest.skip("needs ../shared/motion-samples and KPE_CLI")
    import subprocess
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        corpus = os.path.join(tmp, "c.h5")
        files = sorted(f for f in os.listdir(folder) if f.endswith(".bvh"))[:3]
        subprocess.run([cli, "import", *[os.path.join(folder, f) for f in files], "-o", corpus, "--quiet"], check=True)
        c = kpe.read_corpus(corpus)
    conformed = kpe.conform(c["joints"], offsets=c["offsets"], fps=c["rates"], skeleton=c["skeleton"],
                            up_axis=c["up_axis"], units=c["units"])
    r = kpe.motion_representation(conformed["joints"], conformed["offsets"], skeleton=conformed["skeleton"])
    back = kpe.joints_from_representation(r["features"], r["offsets"], r["rotation"], r["translation"],
                                          skeleton=conformed["skeleton"])
    o = conformed["offsets"]
    even = np.concatenate([conformed["joints"][a:b:2] for a, b in zip(o[:-1], o[1:])])
    assert np.abs(back - even).max() <= 1e-5


@pytest.mark.parametrize("call, message", [
    (lambda j, r: kpe.motion_representation(j[:, :15]),
     r"^kpe\.motion_representation: joints must be KP-form \[frames, 17, 3\] \(kpe\.conform gives them\)$"),
    (lambda j, r: kpe.motion_representation(j, [0, 4]),
     r"^kpe\.motion_representation: .*offsets"),
    (lambda j, r: kpe.motion_representation(np.where(np.arange(10)[:, None, None] == 3, np.nan, j)),
     r"^kpe\.motion_representation: sequence '0' frame 3 joint 0: non-finite coordinate$"),
    (lambda j, r: kpe.motion_representation(j, skeleton="kp99"), r"^kpe\.motion_representation: skeleton: "),
    (lambda j, r: kpe.joints_from_representation(r["features"][:, :50], r["offsets"], r["rotation"], r["translation"]),
     r"^kpe\.joints_from_representation: features must be \[frames, 51\]$"),
    (lambda j, r: kpe.joints_from_representation(r["features"], r["offsets"], [0.0, 1.0], r["translation"]),
     r"^kpe\.joints_from_representation: rotation must be \[1\], one per sequence$"),
    (lambda j, r: kpe.joints_from_representation(r["features"], r["offsets"], r["rotation"], [[0.0, 0.0]]),
     r"^kpe\.joints_from_representation: translation must be \[1, 3\], one per sequence$"),
    (lambda j, r: kpe.joints_from_representation(np.full_like(r["features"], np.inf), r["offsets"], r["rotation"], r["translation"]),
     r"^kpe\.joints_from_representation: features frame 0 column 0: non-finite coordinate$"),
])
def test_bad_input_is_one_line(call, message):
    joints = facing_clip(np.random.default_rng(7), 10)
    r = kpe.motion_representation(joints)
    with pytest.raises(kpe.InputError, match=message) as e:
        call(joints, r)
    assert "\n" not in str(e.value)
