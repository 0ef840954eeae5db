"""The installed kpe as a user gets it, run from outside the checkout:
`cmake --install` (bin/kpe, its help text, the Python module below the prefix)
and `pip install --no-build-isolation CHECKOUT` into a fresh virtual
environment (the module, kpe/bin/kpe, the console script `kpe`).

CTest passes the paths by environment: KPE_SOURCE_DIR (the checkout),
KPE_BUILD_DIR_UNDER_TEST (its CMake build), KPE_PYTHON_INSTALL_DIR (the
module's place below the prefix), KPE_PIP_BUILD_DIR (where pip's build of
setup.py goes, a stable path so that ccache hits), KPE_VERSION (CMake's
project version), CMAKE_COMMAND."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

SOURCE_DIR = Path(os.environ["KPE_SOURCE_DIR"])
BUILD_DIR = Path(os.environ["KPE_BUILD_DIR_UNDER_TEST"])
PYTHON_INSTALL_DIR = os.environ["KPE_PYTHON_INSTALL_DIR"]
PIP_BUILD_DIR = Path(os.environ["KPE_PIP_BUILD_DIR"])
VERSION = os.environ["KPE_VERSION"]
CMAKE = os.environ["CMAKE_COMMAND"]

# Imports kpe, says where from, and extracts the Kinematic Phrases of a
# smooth synthetic motion (kp17 joints, 60 frames at 30 fps).
EXTRACT = """
import numpy as np, kpe
rng = np.random.default_rng(0)
steps = rng.normal(0.0, 0.01, size=(60, 17, 3))
joints = (rng.normal(0.0, 0.4, size=(1, 17, 3)) + np.cumsum(steps, axis=0)).astype(np.float32)
kp = kpe.extract(joints)
assert kp.shape == (60, 392) and kp.dtype == np.int8, (kp.shape, kp.dtype)
assert set(np.unique(kp)) <= {-1, 0, 1} and kp.any()
print(kpe.__file__)
"""


def user_environment(**extra):
    """The caller's environment without what points Python at the build tree."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "KPE_CLI")}
    env.update(extra)
    return env


def run(command, cwd, env):
    done = subprocess.run([str(part) for part in command], cwd=cwd, env=env, capture_output=True, text=True)
    assert done.returncode == 0, f"{' '.join(map(str, command))} exited {done.returncode}:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def check_module(python, package_parent, cwd, env):
    """kpe imports from package_parent under python and extracts."""
    location = Path(run([python, "-c", EXTRACT], cwd, env).strip())
    assert location.parent == package_parent / "kpe", f"kpe imported from {location}, not {package_parent}"


def check_command(kpe, cwd, env):
    """kpe runs: its help (usage lines name it by the path it was run as) and version."""
    assert re.search(r"^Usage: \S*kpe \[OPTIONS\] SUBCOMMAND$", run([kpe, "--help"], cwd, env), re.M)
    assert run([kpe, "--version"], cwd, env).strip() == f"kpe {VERSION}"


def files_of_checkout():
    """The checkout's files, less git's and the build trees (/build*/, ignored)."""
    found = set()
    for root, dirs, files in os.walk(SOURCE_DIR):
        here = Path(root)
        dirs[:] = [d for d in dirs if d not in (".git", "__pycache__") and here / d != BUILD_DIR
                   and not (here == SOURCE_DIR and d.startswith("build"))]
        found.update(here / f for f in files)
    return found


def test_cmake_install(tmp_path):
    # DESTDIR keeps every file in tmp_path, a rule that ignores the prefix too.
    prefix, stage = "/opt/kpe", tmp_path / "stage"
    run([CMAKE, "--install", BUILD_DIR, "--prefix", prefix], tmp_path, user_environment(DESTDIR=str(stage)))
    installed = stage / prefix.lstrip("/")
    outside = [p for p in stage.rglob("*") if p.is_file() and installed not in p.parents]
    assert not outside, f"installed outside the prefix {prefix}: {outside}"

    env = user_environment(PYTHONPATH=str(installed / PYTHON_INSTALL_DIR))
    check_command(installed / "bin" / "kpe", tmp_path, env)
    help_text = (installed / "share" / "doc" / "kpe" / "kpe-help.txt").read_text()
    for usage in ("Usage: kpe [OPTIONS] SUBCOMMAND", "Usage: kpe extract [OPTIONS]", "Usage: kpe kpg eval [OPTIONS]"):
        assert usage in help_text
    check_module(sys.executable, installed / PYTHON_INSTALL_DIR, tmp_path, env)


def test_pip_venv(tmp_path):
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--system-site-packages", venv], tmp_path, user_environment())
    python = venv / "bin" / "python"
    # A fresh build each time (ccache, when there, makes it cheap); --no-index:
    # nothing comes from an index, NumPy from Debian's site-packages.
    env = user_environment(KPE_BUILD_DIR=str(PIP_BUILD_DIR), PIP_DISABLE_PIP_VERSION_CHECK="1",
                           CMAKE_BUILD_PARALLEL_LEVEL=os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2"))
    shutil.rmtree(PIP_BUILD_DIR, ignore_errors=True)
    checkout = files_of_checkout()
    run([venv / "bin" / "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir", SOURCE_DIR],
        tmp_path, env)
    assert files_of_checkout() == checkout, f"pip wrote into the checkout: {files_of_checkout() - checkout}"
    # Built for the venv's interpreter, the one running pip, not /usr/bin/python3.
    cache = (PIP_BUILD_DIR / "cmake" / "CMakeCache.txt").read_text()
    built_for = re.search(r"^KPE_PYTHON_EXECUTABLE:INTERNAL=(.*)$", cache, re.M)
    assert built_for, "the pip build's CMakeCache.txt names no KPE_PYTHON_EXECUTABLE"
    assert Path(built_for.group(1)).parent == venv / "bin", f"built for {built_for.group(1)}, not the venv's python"

    site_packages = Path(run([python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))"],
                             tmp_path, env).strip())
    check_module(python, site_packages, tmp_path, env)
    metadata = run([python, "-c", "import importlib.metadata as m; print(m.version('kpe'))"], tmp_path, env)
    assert metadata.strip() == VERSION
    check_command(venv / "bin" / "kpe", tmp_path, env)
    check_command(site_packages / "kpe" / "bin" / "kpe", tmp_path, env)
