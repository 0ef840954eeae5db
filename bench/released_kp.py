"""The released PyTorch extraction (JOI2KP in kp.py of a checkout of
Foruck/Kinematic-Phrases), for the benchmarks that compare kpe's "official"
profile with it."""
import os
import pickle
import sys
import types


def load_released(folder):
    """(torch, JOI2KP()) or (None, why not). Its module imports smplx,
    joblib and utils.geometry, which only its demo and meta-data loading
    use: smplx and utils.geometry are stubbed and joblib.load reads the
    plain pickle it names, relative to the checkout."""
    if not os.path.exists(os.path.join(folder, "kp.py")):
        return None, f"{folder}: no kp.py (released code absent)"
    try:
        import torch
    except ImportError:
        return None, "torch is not installed (python3-torch)"
    joblib = types.ModuleType("joblib")
    joblib.load = lambda path: pickle.load(open(os.path.join(folder, path), "rb"))
    sys.modules.setdefault("joblib", joblib)
    sys.modules.setdefault("smplx", types.ModuleType("smplx"))
    geometry = types.ModuleType("utils.geometry")
    geometry.canonicalize_smplx = None
    sys.modules.setdefault("utils", types.ModuleType("utils"))
    sys.modules.setdefault("utils.geometry", geometry)
    sys.path.insert(0, folder)
    import contextlib
    import io
    with contextlib.redirect_stdout(io.StringIO()):  # its constructor prints the column count
        import kp as released  # noqa: E402
        model = released.JOI2KP()
    return (torch, model), None
