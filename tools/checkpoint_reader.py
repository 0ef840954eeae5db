"""Reads the tensors of a PyTorch checkpoint without running code from it.

A checkpoint is a pickle, and unpickling calls whatever the file names
(os.system included), so it is read in three steps:

1. The file must be torch.save's zip archive (PyTorch 1.6 and later) whose
   members are stored, not compressed (torch.save never compresses), and
   whose pickle (data.pkl) is at most MAX_PICKLE_BYTES: what it costs in
   memory is then bounded by its size.
2. The pickle is run once with inert stand-ins: only the names a file of
   tensors and plain containers uses are allowed (collections.OrderedDict,
   torch.Size, torch's storage types, _rebuild_tensor_v2 and
   _rebuild_parameter), none
   of them called, and each storage must declare exactly the bytes of its
   record and each tensor lie inside its storage. (torch 1.13 trusts the
   declared count: a 24-byte record declaring 1e9 elements became a tensor
   reading past its buffer.)
3. torch.load(weights_only=True) then builds the tensors; where it cannot
   read a plain value (torch 1.13's knows no floats, which a Lightning
   checkpoint's optimizer state holds), the checking unpickler of step 2
   builds them itself, each tensor a view of its record's bytes.

Each refusal is a CheckpointError whose message is one line saying what
the file holds and what to do about it.
"""

import collections
import io
import os
import pickle
import re
import stat
import zipfile

MAX_PICKLE_BYTES = 64 << 20

# Bytes per element and torch dtype of the storage types torch.save names ("torch FloatStorage").
STORAGE_TYPES = {
    "UntypedStorage": (1, "uint8"), "ByteStorage": (1, "uint8"), "CharStorage": (1, "int8"),
    "BoolStorage": (1, "bool"), "ShortStorage": (2, "int16"), "HalfStorage": (2, "float16"),
    "BFloat16Storage": (2, "bfloat16"), "IntStorage": (4, "int32"), "FloatStorage": (4, "float32"),
    "LongStorage": (8, "int64"), "DoubleStorage": (8, "float64"), "ComplexFloatStorage": (8, "complex64"),
    "ComplexDoubleStorage": (16, "complex128"),
}

SAVE_STATE_DICT = ("save its state_dict() instead, where you trust the file: "
                   "torch.save(model.state_dict(), PATH)")


class CheckpointError(Exception):
    """A checkpoint refused: the message is one line (without the file name)."""


def shown(text):
    """`text` on one line: control characters and other unprintables escaped."""
    text = str(text)
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)


def first_line(error):
    lines = str(error).strip().splitlines()
    return shown(lines[0] if lines else type(error).__name__)


class _Storage:
    def __init__(self, key, numel, flat=None):
        self.key, self.numel, self.flat = key, numel, flat  # flat: its elements as a 1-D tensor, when built


class _StorageType:
    def __init__(self, name):
        self.name = name
        self.item_size, self.dtype = STORAGE_TYPES[name]


def _is_int(value):
    return isinstance(value, int) and not isinstance(value, bool)


def _rebuild_tensor(storage, offset, size, stride, *rest):
    """Checks a tensor's place in its storage; returns the tensor (a view of
    a built storage) or its shape."""
    if not isinstance(storage, _Storage):
        raise CheckpointError("a tensor is built on something other than a storage of the archive")
    if not (_is_int(offset) and isinstance(size, tuple) and isinstance(stride, tuple) and len(size) == len(stride)
            and all(map(_is_int, size + stride))):
        raise CheckpointError(f"a tensor of storage {shown(storage.key)} has a malformed offset, shape or stride")
    if offset < 0 or any(n < 0 for n in size) or any(s < 0 for s in stride):
        raise CheckpointError(f"a tensor of storage {shown(storage.key)} has a negative offset, size or stride")
    if 0 not in size:
        last = offset + sum((n - 1) * s for n, s in zip(size, stride))
        if last >= storage.numel:
            raise CheckpointError(f"a tensor of shape {list(size)} reaches element {last} of storage "
                                  f"{shown(storage.key)}, which has {storage.numel}")
    return storage.flat.as_strided(size, stride, offset) if storage.flat is not None else size


def _rebuild_parameter(data, *rest):
    return data


class _InertUnpickler(pickle.Unpickler):
    """Runs the pickle with stand-ins for the names it may use; anything
    else is refused before it is looked up. With `read` (a record's key ->
    its bytes) the storages and tensors are built from the records, else
    only checked."""

    def __init__(self, data, records, read=None):
        super().__init__(io.BytesIO(data))
        self.records, self.read, self.storages = records, read, {}

    def find_class(self, module, name):
        if (module, name) == ("collections", "OrderedDict"):
            return collections.OrderedDict
        if (module, name) == ("torch", "Size"):
            return tuple
        if module == "torch" and name in STORAGE_TYPES:
            return _StorageType(name)
        if module == "torch._utils" and name == "_rebuild_tensor_v2":
            return _rebuild_tensor
        if module == "torch._utils" and name == "_rebuild_parameter":
            return _rebuild_parameter
        raise CheckpointError(f"holds a pickled {shown(module)}.{shown(name)}, not only tensors and plain containers "
                              f"(loading it would run code the file chooses); {SAVE_STATE_DICT}, or name the model's "
                              "factory with --module")

    def persistent_load(self, pid):
        if not (isinstance(pid, tuple) and len(pid) == 5 and pid[0] == "storage"
                and isinstance(pid[1], _StorageType) and isinstance(pid[2], str) and _is_int(pid[4])):
            raise CheckpointError(f"its pickle references {shown(repr(pid)[:80])}, not a storage of the archive")
        _, storage_type, key, _, numel = pid
        if key not in self.records:
            raise CheckpointError(f"storage {shown(key)} has no record data/{shown(key)} in the archive")
        declared, held = numel * storage_type.item_size, self.records[key]
        if numel < 0 or declared != held:
            raise CheckpointError(f"storage {shown(key)} declares {numel} elements of {storage_type.name} "
                                  f"({declared} bytes); its record holds {held} bytes")
        if key not in self.storages:
            self.storages[key] = _Storage(key, numel, self.read and self._built(key, storage_type))
        return self.storages[key]

    def _built(self, key, storage_type):
        import torch
        dtype = getattr(torch, storage_type.dtype)
        data = self.read(key)
        return torch.frombuffer(bytearray(data), dtype=dtype) if data else torch.empty(0, dtype=dtype)


def _archive(path):
    """The pickle of the zip archive at `path` and its records' sizes by key."""
    try:
        archive = zipfile.ZipFile(path)
    except zipfile.BadZipFile as e:
        raise CheckpointError(f"not a zip archive, as torch.save writes since PyTorch 1.6 ({first_line(e)}); "
                              "a checkpoint of an older PyTorch: re-save it with torch.save in a recent one, "
                              "where you trust it") from None
    with archive:
        members = archive.infolist()
        pickles = [m for m in members if m.filename.endswith("/data.pkl") and m.filename.count("/") == 1]
        if len(pickles) != 1:
            raise CheckpointError(f"a zip archive with {len(pickles)} data.pkl at its top, not torch.save's one")
        prefix = pickles[0].filename[:-len("data.pkl")] + "data/"
        records = {}
        for m in members:
            if m.compress_type != zipfile.ZIP_STORED:
                raise CheckpointError(f"member {shown(m.filename)} is compressed; torch.save stores its records "
                                      "uncompressed")
            if m.filename.startswith(prefix):
                records[m.filename[len(prefix):]] = m.file_size
        if pickles[0].file_size > MAX_PICKLE_BYTES:
            raise CheckpointError(f"its pickle is {pickles[0].file_size} bytes; a checkpoint's is at most "
                                  f"{MAX_PICKLE_BYTES} bytes")
        try:
            return archive.read(pickles[0]), records, prefix
        except (zipfile.BadZipFile, OSError, EOFError) as e:
            raise CheckpointError(f"cannot read its pickle: {first_line(e)}") from None


def _unpickled(data, records, read=None):
    try:
        return _InertUnpickler(data, records, read).load()
    except CheckpointError:
        raise
    except Exception as e:  # any malformed pickle: a stand-in got arguments it does not take, a truncated stream
        raise CheckpointError(f"its pickle is damaged: {type(e).__name__}: {first_line(e)}") from None


def _built_from_records(path, data, records, prefix):
    """The checkpoint's objects built by the checking unpickler itself, the
    storages read from their (checked) records."""
    with zipfile.ZipFile(path) as archive:
        try:
            return _unpickled(data, records, lambda key: archive.read(prefix + key))
        except (zipfile.BadZipFile, OSError, EOFError) as e:
            raise CheckpointError(f"cannot read a record: {first_line(e)}") from None


def check_checkpoint(path):
    """Steps 1 and 2 of the module's description for the file at `path`;
    returns its pickle, its records' sizes and their prefix."""
    try:
        info = os.stat(path)
    except OSError as e:
        raise CheckpointError(f"cannot read: {e.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise CheckpointError("not a regular file")
    data, records, prefix = _archive(path)
    _unpickled(data, records)
    return data, records, prefix


def load_tensors(path):
    """The state_dict of the checkpoint at `path` (a state_dict itself, or a
    Lightning checkpoint's "state_dict"): names to tensors."""
    checked = check_checkpoint(path)
    import torch
    try:
        obj = torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError as e:
        reason = first_line(e).rpartition("WeightsUnpickler error: ")[2]
        if not re.fullmatch(r"Unsupported operand \d+", reason):
            raise CheckpointError(f"refused by torch.load(weights_only=True): {reason}") from None
        # torch 1.13's weights_only loader knows no floats (BINFLOAT), which
        # a Lightning checkpoint's optimizer state holds: the checking
        # unpickler, which has just passed the file, builds it instead.
        obj = _built_from_records(path, *checked)
    except Exception as e:
        raise CheckpointError(f"torch.load: {type(e).__name__}: {first_line(e)}") from None
    return state_dict_of(obj, "the file")


def state_dict_of(obj, what):
    """`obj`'s names to tensors: a dict of them, or a dict holding one as
    "state_dict"; CheckpointError for anything else."""
    import torch
    if isinstance(obj, dict) and isinstance(obj.get("state_dict"), dict):
        obj = obj["state_dict"]
    if not isinstance(obj, dict):
        raise CheckpointError(f"{what} holds a {type(obj).__name__}, not a state_dict (names to tensors)")
    for key, value in obj.items():
        if not isinstance(key, str):
            raise CheckpointError(f"{what} has a key {shown(repr(key)[:80])}, not a tensor name")
        if not isinstance(value, torch.Tensor):
            raise CheckpointError(f"{shown(key)} is not a tensor (a {type(value).__name__})")
    return obj
