"""Where export_model.py writes, as kpe writes its outputs: to a temporary
file beside OUTPUT, renamed there (nothing partial is left), never over a
checkpoint (also through a link), an existing OUTPUT only with --force."""

import os
import tempfile

from checkpoint_reader import first_line, shown
from model_sources import write_group


class OutputError(Exception):
    """The output cannot be written: one line (without the file name)."""


def check_output(output_path, checkpoint, force):
    """OutputError unless `output_path` may be written: never the checkpoint
    itself (also through a link), an existing file only with `force`."""
    # samefile compares device and inode: it sees through symbolic links, hard links and "dir/../".
    if checkpoint and os.path.exists(output_path) and os.path.exists(checkpoint) and os.path.samefile(output_path,
                                                                                                      checkpoint):
        raise OutputError(f"is the input {shown(checkpoint)}; the exporter never writes over its input")
    if os.path.lexists(output_path) and not force:
        raise OutputError("output exists (use --force to overwrite)")
    if os.path.isdir(output_path):
        raise OutputError("is a directory")


def write_output(output_path, groups, force, before_rename=None):
    """Writes the weights file (`groups`: "encoder" / "decoder" -> (tensors,
    attributes)) to a temporary file beside `output_path` and renames it
    there: an existing file is replaced only with `force` (and without it one
    created meanwhile is kept: the temporary file is linked, which fails on
    an existing name); nothing is left on failure. `before_rename(path)` may
    look at the written file first (--check) and raise to keep it from
    `output_path`."""
    import h5py
    directory, name = os.path.split(os.path.abspath(output_path))
    try:
        fd, temporary = tempfile.mkstemp(prefix=f".{name}.export-tmp-", dir=directory, suffix=".h5")
    except OSError as e:
        raise OutputError(f"cannot write in {shown(directory)}: {e.strerror}") from None
    os.close(fd)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp's 0600 is for the name's sake, not the output's
        with h5py.File(temporary, "w") as f:
            for group, (tensors, attrs) in groups.items():
                write_group(f, group, tensors, attrs)
        if before_rename:
            before_rename(temporary)
        if force:
            os.replace(temporary, output_path)
        else:
            os.link(temporary, output_path)
    except FileExistsError:
        raise OutputError("output exists (use --force to overwrite)") from None
    except OSError as e:
        raise OutputError(f"cannot write: {shown(e.strerror) if e.strerror else first_line(e)}") from None
    finally:
        if os.path.lexists(temporary):
            os.unlink(temporary)
