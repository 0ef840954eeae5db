"""BVH files (`kpe import --format bvh --strict`): counts at and past their
limits, hierarchies thousands of levels deep, End Sites by the hundred
thousand, absurd frame times, hostile text."""

import os
import re

from fuzz import text
from fuzz.kinds import SAMPLES, Invalid, Kind, corpus_must_extract
from fuzz.runner import Valid

FRAME_TIMES = (b"0", b"-0.01", b"nan", b"inf", b"1e-320", b"1e-7", b"1e308", b"0." + b"0" * 400 + b"1", b"abc")


class Bvh(Kind):
    name = "bvh"
    ext = ".bvh"

    def seeds(self, kpe, folder):
        bvh = os.path.join(SAMPLES, "bvh", "cmu", "131_03.bvh")
        if not os.path.exists(bvh):
            return []
        # The hierarchy and a few frames: damage in either part matters.
        with open(bvh, "rb") as f:
            lines = f.read().replace(b"\r\n", b"\n").split(b"\n")
        motion = lines.index(b"MOTION")
        frames = lines[motion + 3:motion + 13]
        self.hierarchy = lines[:motion]
        self.frame_time = lines[motion + 2]
        self.frames = frames
        self.channels = sum(int(m.group(1)) for m in re.finditer(rb"CHANNELS (\d+)", b"\n".join(self.hierarchy)))
        path = os.path.join(folder, "clip.bvh")
        with open(path, "wb") as f:
            f.write(self.assemble())
        return [path]

    def assemble(self, hierarchy=None, frames_line=None, frame_time=None, frames=None):
        hierarchy = self.hierarchy if hierarchy is None else hierarchy
        frames = self.frames if frames is None else frames
        frames_line = b"Frames: %d" % len(frames) if frames_line is None else frames_line
        return b"\n".join(hierarchy + [b"MOTION", frames_line, frame_time or self.frame_time] + frames) + b"\n"

    def commands(self, kpe, path, out_dir, seed):
        return [[kpe, "import", path, "-o", os.path.join(out_dir, "out.h5"), "--format", "bvh", "--strict", "-q"]]

    def check_accepted(self, kpe, run, out_dir, rerun):
        corpus_must_extract(kpe, run, out_dir, rerun)

    def after_root_channels(self, block):
        """The hierarchy with `block` (lines) inserted as children of the root."""
        at = next(i for i, line in enumerate(self.hierarchy) if b"CHANNELS" in line) + 1
        return self.hierarchy[:at] + block + self.hierarchy[at:]

    # ---- structure ----

    def gen_frames_count(self, rng, path, seed):
        """Frames: at the limits, and counts whose product with the channels
        (or with the bytes of a float or double) wraps size_t to a few."""
        c = self.channels
        wraps = [-(-(1 << 64) // (c * size)) + j for size in (1, 4, 8) for j in (0, 1, 2)]
        count = rng.choice(wraps + [0, 1, 11, 2 ** 31 - 1, 2 ** 31, 2 ** 32, 2 ** 63 - 1, 2 ** 63, 2 ** 64 - 1,
                                    2 ** 64, 10 ** 30, -1])
        self.write(path, self.assemble(frames_line=b"Frames: %d" % count))
        return "Frames: %d (%d channels)" % (count, c)

    def gen_channels_count(self, rng, path, seed):
        count = rng.choice((0, 1, 7, 2 ** 31 - 1, 2 ** 31, 2 ** 32 + 3, 2 ** 63, 2 ** 64 + 3, -1, 10 ** 30))
        positions = [i for i, line in enumerate(self.hierarchy) if b"CHANNELS" in line]
        i = rng.choice(positions)
        hierarchy = list(self.hierarchy)
        hierarchy[i] = re.sub(rb"CHANNELS \d+", b"CHANNELS %d" % count, hierarchy[i])
        self.write(path, self.assemble(hierarchy=hierarchy))
        return "CHANNELS %d at line %d" % (count, i + 1)

    def gen_frame_time(self, rng, path, seed):
        value = rng.choice(FRAME_TIMES)
        self.write(path, self.assemble(frame_time=b"Frame Time: " + value))
        how = "Frame Time: %s" % value[:40].decode()
        return Invalid(how) if value in (b"0", b"-0.01", b"nan", b"inf", b"1e-320", b"abc") else how

    def gen_deep_nesting(self, rng, path, seed):
        """A chain of joints thousands of levels deep (each with its three
        rotations in every frame, so the file stays valid at any depth)."""
        depth = rng.choice((1000, 10000, 40000, 100000))
        block = [b"JOINT d\n{\nOFFSET 0 0 0.1\nCHANNELS 3 Zrotation Yrotation Xrotation"] * depth
        block += [b"End Site\n{\nOFFSET 0 0 0.1\n}"] + [b"}"] * depth
        frames = [frame + b" 0 0 0" * depth for frame in self.frames]
        self.write(path, self.assemble(hierarchy=self.after_root_channels(block), frames=frames))
        return "%d levels deep" % depth

    def gen_end_sites(self, rng, path, seed):
        """End Sites by the hundred thousand under one joint (they have no
        channels: the frames stay valid), over more frames."""
        count = rng.choice((10000, 100000, 300000))
        block = [b"End Site\n{\nOFFSET 0 0 1\n}"] * count
        frames = self.frames * rng.choice((1, 10, 30))
        self.write(path, self.assemble(hierarchy=self.after_root_channels(block), frames=frames))
        return "%d End Sites, %d frames" % (count, len(frames))

    def gen_names(self, rng, path, seed):
        hierarchy = list(self.hierarchy)
        positions = [i for i, line in enumerate(hierarchy) if line.strip().startswith((b"JOINT", b"ROOT"))]
        i = rng.choice(positions)
        name = text.hostile_string(rng)
        hierarchy[i] = hierarchy[i].split(b" ")[0] + b" " + name
        self.write(path, self.assemble(hierarchy=hierarchy))
        return Invalid("joint name %r" % name) if b"\x00" in name else "joint name %r" % name

    def gen_text(self, rng, path, seed):
        """BOM, CR-only or mixed line ends, NUL bytes, invalid UTF-8."""
        data = self.assemble()
        how = rng.choice(("bom", "line-ends", "nul", "invalid-utf8"))
        if how == "bom":
            data = text.BOM + data
        elif how == "line-ends":
            data, ends = text.line_ends(data, rng)
            how = "line ends " + ends
        else:
            piece = b"\x00" if how == "nul" else b"\xff\xc0"
            at = rng.randrange(len(data))
            data = data[:at] + piece + data[at:]
        self.write(path, data)
        # A BOM, CR-only or CRLF line ends are still a valid BVH file (mixed ends,
        # NUL and invalid UTF-8 need not be).
        return Valid(how) if how == "bom" or how.startswith("line ends") and how != "line ends mixed" else how

    def gen_values(self, rng, path, seed):
        """Frame values non-finite, absurd, too many or too few."""
        frames = list(self.frames)
        i = rng.randrange(len(frames))
        values = frames[i].split()
        how = rng.choice(("nan", "inf", "1e308", "1e-320", "digits", "more", "fewer"))
        if how == "more":
            values += [b"0"] * rng.choice((1, 1000, 1000000))
        elif how == "fewer":
            values = values[: rng.randrange(len(values))]
        else:
            values[rng.randrange(len(values))] = b"9" * 5000 if how == "digits" else how.encode()
        frames[i] = b" ".join(values)
        self.write(path, self.assemble(frames=frames))
        return "frame %d: %s" % (i, how)
