"""The input kinds: each knows its seeds, its structure generators and the
kpe commands a mutant goes through."""

import os
import shutil
import subprocess

from fuzz import flips
from fuzz.runner import Invalid

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
SAMPLES = os.path.join(REPO, "..", "shared", "motion-samples")
DECODE_FIXTURES = os.path.join(REPO, "tests", "data", "decode")


def quiet(cmd, **kwargs):
    """A setup command of the harness itself (not a fuzzed run)."""
    return subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, **kwargs)


class Kind:
    """One input kind. A subclass sets name and ext, and defines seeds()
    and commands(); its structure generators are methods named gen_NAME
    (rng, path, seed) that write a mutant at `path` and say what it is."""
    name = ""
    ext = ""
    expected_files = ()  # files a failed run may leave in the output folder

    def seeds(self, kpe, folder):
        raise NotImplementedError

    def commands(self, kpe, path, out_dir, seed):
        raise NotImplementedError

    def install(self, mutant, out_dir):
        """Where the commands find the mutant (most read it where it is)."""
        return mutant

    def check_accepted(self, kpe, run, out_dir, rerun):
        """On exit 0: faults in what the run wrote (rerun(cmd) runs kpe under the same limits)."""

    def edited_copy(self, seed, path, edit, *args):
        """The seed copied to path, then edit(path, *args): what it did."""
        shutil.copyfile(seed, path)
        return edit(path, *args)

    def write(self, path, data):
        with open(path, "wb") as f:
            f.write(data)

    def generators(self):
        names = sorted(n[4:] for n in dir(self) if n.startswith("gen_"))
        return ["flip"] + names

    def generate(self, name, rng, path, seed):
        if name == "flip":
            with open(seed, "rb") as f:
                data, how = flips.flip(f.read(), rng)
            with open(path, "wb") as f:
                f.write(data)
            return how
        return getattr(self, "gen_" + name)(rng, path, seed)


def all_kinds():
    from fuzz.kinds import arrays, bvh, corpus, decoder, kp, mdm_pickle, partial, text_files
    kinds = [corpus.Corpus(), kp.KpFile(), bvh.Bvh(), arrays.Npy(), arrays.Npz(), mdm_pickle.MdmPickle(),
             decoder.Weights(), decoder.Latents(), partial.Partial(), text_files.Captions(), text_files.Prompts()]
    return {k.name: k for k in kinds}


def absurd_root_fps(path, rng, only=None):
    """The file's fps attribute at or past its limits: non-positive or
    non-finite ones must be refused (by the subcommands `only`, or all)."""
    from fuzz import h5edit
    value = rng.choice(h5edit.ABSURD_NUMBERS)
    h5edit.set_attribute(path, "/", "fps", value)
    how = "fps %r" % value
    return how if 1e-300 < value < float("inf") else Invalid(how, only)


def corpus_must_extract(kpe, run, out_dir, rerun, corpus="out.h5"):
    """An import that exits 0 must write a corpus kpe itself reads: one that
    `kpe extract` refuses (an invalid UTF-8 caption, an fps of inf) is a fault."""
    path = os.path.join(out_dir, corpus)
    if not os.path.exists(path):
        return
    check = rerun([kpe, "extract", path, "-o", os.path.join(out_dir, "check-kp.h5"), "--device", "cpu", "-q"])
    if check.code != 0:
        run.faults.append("bad-output")
        run.notes.append("its output refused by kpe extract: %s" % check.err.strip()[:300])
