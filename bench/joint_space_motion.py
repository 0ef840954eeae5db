"""Motion pieces of the joint-space measurements (bench/joint_space_measurements.py):
the test clips in KP form, the random frame masks, the baselines that fill masked
frames from the known ones (linear interpolation, the nearest known frame), the
way back from the model's 15 fps to 30 fps, the seams of `kpe interpolate`, and
the figures (MPJPE, KP agreement, the KPG rule).

Frames: the clips are measured at kpe's 30 fps, in the input's frames, as the
`kpe` commands write them. The model sees the even frames (its 15 fps frames,
docs/file-layouts.md#joint-space-motion-representation); a mask is drawn on the
model frames and covers each masked model frame i as the 30 fps frames 2i and
2i + 1, so that the model and the baselines are told the same frames (a mask
of single 30 fps frames would leave the model frames of odd masked frames known
while the baselines could not use them)."""
import numpy as np

import kpe

FRAME_STEP = 2  # 30 fps frames per model frame


class Clips:
    """Clips in KP form: conformed joints [F, 17, 3] at 30 fps, offsets
    [N + 1], names, the joints the skeleton has (present [17]), the KP
    columns it has (available [392]) and the KP [F, 392] (the ground truth)."""

    def __init__(self, corpus, kp=None):
        """`corpus` as kpe.read_corpus gives it; `kp` its KP as `kpe extract`
        gives them (the caller checks them), else extracted here."""
        form = dict(skeleton=corpus["skeleton"], fps=corpus["rates"], up_axis=corpus["up_axis"],
                    units=corpus["units"], offsets=corpus["offsets"])
        conformed = kpe.conform(corpus["joints"], names=corpus["names"], **form)
        self.joints = conformed["joints"]
        self.offsets = conformed["offsets"]
        self.names = list(corpus["names"])
        self.skeleton = corpus["skeleton"]  # the source's: which joints and phrases exist
        self.kp = kp_of(self.joints, self.offsets, self.skeleton) if kp is None else kp
        self.present = np.abs(self.joints).reshape(-1, 17 * 3).max(0).reshape(17, 3).max(1) > 0
        self.available = kpe.available(corpus["skeleton"])

    def __len__(self):
        return len(self.names)

    def clip(self, n):
        return self.joints[self.offsets[n]:self.offsets[n + 1]]

    def clip_kp(self, n):
        return self.kp[self.offsets[n]:self.offsets[n + 1]]


def model_frames(frames):
    return (frames + FRAME_STEP - 1) // FRAME_STEP


def random_masks(lengths, ratio, seed):
    """Per clip of `lengths` 30 fps frames: bool [T] (True: masked), round(ratio M)
    of its M model frames drawn without replacement (at least one kept known),
    each as its two 30 fps frames."""
    rng = np.random.default_rng(seed)
    masks = []
    for frames in lengths:
        m = model_frames(int(frames))
        count = min(int(round(ratio * m)), m - 1)
        masked = np.zeros(m, bool)
        masked[rng.choice(m, count, replace=False)] = True
        masks.append(np.repeat(masked, FRAME_STEP)[:frames])
    return masks


def fill_linear(joints, masked):
    """Masked frames by linear interpolation of the nearest known frames on
    each side (the nearest known frame past the first or last known one)."""
    known = np.flatnonzero(~masked)
    frames = np.arange(len(joints))
    flat = joints.reshape(len(joints), -1)
    out = np.empty_like(flat)
    for column in range(flat.shape[1]):
        out[:, column] = np.interp(frames, known, flat[known, column])
    out[~masked] = flat[~masked]
    return out.reshape(joints.shape)


def fill_nearest(joints, masked):
    """Masked frames as the nearest known frame (the earlier one on a tie)."""
    known = np.flatnonzero(~masked)
    frames = np.arange(len(joints))
    right = np.clip(np.searchsorted(known, frames), 0, len(known) - 1)
    left = np.clip(right - 1, 0, len(known) - 1)
    pick = np.where(np.abs(frames - known[left]) <= np.abs(known[right] - frames), known[left], known[right])
    return joints[pick]


def join_seams(decoded, given, masked):
    """Output frames as `kpe interpolate` joins them (engine/joint/gaps.h): a
    known frame as given; a masked one as decoded plus the residual (given -
    decoded) of the known frames bounding its gap, blended linearly in frame
    index (the one bounding frame's residual at a clip's ends)."""
    residual = np.zeros_like(decoded)
    residual[~masked] = given[~masked] - decoded[~masked]
    out = decoded + fill_linear(residual, masked)
    out[~masked] = given[~masked]
    return out


def to_30fps(model_joints, frames):
    """A 15 fps output [M, 17, 3] at the input's `frames` 30 fps frames: the
    even frames as decoded, the odd ones halfway between their neighbours
    (the last odd frame of an even count as the frame before it)."""
    out = np.empty((frames, *model_joints.shape[1:]), np.float32)
    out[0::FRAME_STEP] = model_joints[: (frames + 1) // FRAME_STEP]
    odd = frames // FRAME_STEP
    following = np.minimum(np.arange(odd) + 1, len(model_joints) - 1)
    out[1::FRAME_STEP] = 0.5 * (model_joints[:odd] + model_joints[following])
    return out


def mpjpe_sums(predicted, truth, frames, present, root_relative=False):
    """(sum of joint errors in metres, count) over `frames` (bool [T]) and the
    present joints: pooled over clips, then divided, so that each frame counts
    once. root_relative: each frame's pelvis (joint 0) subtracted first (the
    pose alone, without the trajectory)."""
    p, t = predicted[frames], truth[frames]
    if root_relative:
        p, t = p - p[:, :1], t - t[:, :1]
    error = np.linalg.norm(p[:, present] - t[:, present], axis=-1)
    return float(error.sum()), int(error.size)


def kp_of(joints, offsets, skeleton):
    """KP [F, 392] of KP-form joints of a `skeleton` source, as `kpe extract`
    gives them on its corpus (the phrases the skeleton lacks are 0)."""
    kp = kpe.extract(np.ascontiguousarray(joints, np.float32), skeleton="kp17", offsets=offsets, device="cpu")
    kp[:, ~kpe.available(skeleton)] = 0
    return kp


def longest_run(values, sign):
    """The longest run of consecutive frames of `values` equal to `sign`."""
    best = run = 0
    for v in values:
        run = run + 1 if v == sign else 0
        best = max(best, run)
    return best
