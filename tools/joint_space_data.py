"""Training clips of the motion-KP joint space, read through the kpe module:
a corpus's motion conformed to KP form (kpe.conform: kp17 order, metres,
z up, 30 fps), its KP as `kpe extract` gives them (kpe.extract on the
corpus as stored), and random windows of 30-150 frames at the model's
15 fps: the even 30 fps frames, canonicalised per window by
kpe.motion_representation, with the KP of the same frames."""
import numpy as np
import torch

import kpe

MODEL_FRAME_STEP = 2  # 30 fps frames per 15 fps frame


class Clips:
    def __init__(self, corpus_path, min_frames=30, max_frames=150):
        c = kpe.read_corpus(corpus_path)
        form = dict(skeleton=c["skeleton"], fps=c["rates"], up_axis=c["up_axis"], units=c["units"], offsets=c["offsets"])
        conformed = kpe.conform(c["joints"], names=c["names"], **form)
        kp, kp_offsets = kpe.extract(c["joints"], device="cpu", return_offsets=True, **form)
        if not np.array_equal(kp_offsets, conformed["offsets"]):
            raise ValueError(f"{corpus_path}: the KP and the conformed motion have different frames")
        self.path = corpus_path
        self.skeleton = conformed["skeleton"]
        self.joints = conformed["joints"]  # [F30, 17, 3]
        self.kp = kp  # int8 [F30, 392]
        self.offsets = conformed["offsets"]
        self.names = c["names"]
        self.min_frames, self.max_frames = min_frames, max_frames
        lengths = (np.diff(self.offsets) + MODEL_FRAME_STEP - 1) // MODEL_FRAME_STEP  # 15 fps frames
        self.usable = np.flatnonzero(lengths >= min_frames)
        if len(self.usable) == 0:
            raise ValueError(f"{corpus_path}: no sequence has {min_frames} frames at 15 fps")
        self.lengths = lengths

    def frames(self):
        return int(self.lengths[self.usable].sum())

    def windows(self, rng, count):
        """`count` random (sequence, first 15 fps frame, 15 fps frames): one
        length L ~ U[min_frames, max_frames] per batch (as ACTOR's batches,
        so that nothing is padded), windows drawn uniformly among all of
        that length (a sequence in proportion to its windows)."""
        longest = int(self.lengths[self.usable].max())
        length = int(rng.integers(self.min_frames, min(self.max_frames, longest) + 1))
        eligible = self.usable[self.lengths[self.usable] >= length]
        weights = (self.lengths[eligible] - length + 1).astype(np.float64)
        sequences = rng.choice(eligible, size=count, p=weights / weights.sum())
        return [(int(n), int(rng.integers(0, self.lengths[n] - length + 1)), length) for n in sequences]

    def batch(self, windows):
        """Padded tensors of `windows`: features [B, T, 51] (not normalised),
        kp float [B, T, 392] in {-1, 0, 1}, mask bool [B, T]."""
        pieces, kps, offsets = [], [], [0]
        for n, first, length in windows:
            begin = self.offsets[n] + MODEL_FRAME_STEP * first
            end = begin + MODEL_FRAME_STEP * (length - 1) + 1  # 2L - 1 frames at 30 fps: L even ones
            pieces.append(self.joints[begin:end])
            kps.append(self.kp[begin:end:MODEL_FRAME_STEP])
            offsets.append(offsets[-1] + end - begin)
        r = kpe.motion_representation(np.concatenate(pieces), np.array(offsets, dtype=np.int64), skeleton=self.skeleton)
        longest = max(w[2] for w in windows)
        features = np.zeros((len(windows), longest, r["features"].shape[1]), np.float32)
        kp = np.zeros((len(windows), longest, self.kp.shape[1]), np.float32)
        mask = np.zeros((len(windows), longest), bool)
        for b, (_, _, length) in enumerate(windows):
            features[b, :length] = r["features"][r["offsets"][b]:r["offsets"][b + 1]]
            kp[b, :length] = kps[b]
            mask[b, :length] = True
        return torch.from_numpy(features), torch.from_numpy(kp), torch.from_numpy(mask)


def joints_of_features(features):
    """Canonical joints [..., 17, 3] of features [..., 51] (the layout of
    engine/joint/motion_representation.h: the pelvis, then each other joint
    minus the pelvis); differentiable, for the joint loss."""
    rows = features.reshape(*features.shape[:-1], 17, 3)
    pelvis = rows[..., :1, :]
    return torch.cat((pelvis, rows[..., 1:, :] + pelvis), -2)
