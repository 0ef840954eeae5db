"""The Python package kpe built by CMake, for `pip install --no-build-isolation .`
(pyproject.toml has the metadata).

CMake configures the checkout for the interpreter running this file
(-DPython3_EXECUTABLE=sys.executable) without tests or benchmarks, builds only
the targets kpe_python (kpe._kpe) and kpe (the command), in Release, through
ccache when it is installed; the wheel gets the package's Python files, kpe._kpe
and the command as kpe/bin/kpe (the console script `kpe` runs it, see
kpe/__main__.py).

Environment: KPE_BUILD_DIR, where the CMake build and setuptools' own files go
(default build-pip in the checkout, ignored by git as the CMake build trees are:
a stable path, so ccache hits on a rebuild);
CMAKE_BUILD_PARALLEL_LEVEL, the build's jobs (default: every core).
"""
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE_DIR = Path(__file__).resolve().parent
BUILD_DIR = Path(os.environ.get("KPE_BUILD_DIR") or SOURCE_DIR / "build-pip").resolve()
CMAKE_BUILD_DIR = BUILD_DIR / "cmake"


def project_version():
    """The version of project(kpe VERSION x.y.z) in CMakeLists.txt, which kpe.__version__ reports too."""
    found = re.search(r"project\(kpe VERSION ([0-9.]+)", (SOURCE_DIR / "CMakeLists.txt").read_text())
    if not found:
        sys.exit("setup.py: CMakeLists.txt has no project(kpe VERSION ...)")
    return found.group(1)


class CMakeBuild(build_ext):
    """Builds kpe._kpe and the kpe command with CMake instead of compiling sources itself."""

    def build_extension(self, ext):
        configure = ["cmake", "-S", SOURCE_DIR, "-B", CMAKE_BUILD_DIR, "-DCMAKE_BUILD_TYPE=Release",
                     f"-DPython3_EXECUTABLE={sys.executable}", "-DKPE_BUILD_PYTHON=ON",
                     "-DKPE_BUILD_TESTS=OFF", "-DKPE_BUILD_BENCHMARKS=OFF"]
        if shutil.which("ccache"):
            configure += ["-DCMAKE_C_COMPILER_LAUNCHER=ccache", "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        build = ["cmake", "--build", CMAKE_BUILD_DIR, "--target", "kpe_python", "kpe"]
        if "CMAKE_BUILD_PARALLEL_LEVEL" not in os.environ:
            build += ["--parallel", str(os.cpu_count() or 1)]
        for command in (configure, build):
            subprocess.run([str(part) for part in command], check=True)

        # pybind11 names the module with the suffix of the interpreter it was
        # built for: a module for another one is not there.
        module = CMAKE_BUILD_DIR / "python" / "kpe" / f"_kpe{sysconfig.get_config_var('EXT_SUFFIX')}"
        if not module.exists():
            sys.exit(f"setup.py: CMake did not build {module} for {sys.executable} "
                     f"(see 'Python module kpe' in its output above)")
        destination = Path(self.get_ext_fullpath(ext.name))
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(module, destination)
        (destination.parent / "bin").mkdir(exist_ok=True)
        shutil.copy2(CMAKE_BUILD_DIR / "kpe", destination.parent / "bin" / "kpe")


# setuptools' build/ and kpe.egg-info go there too, not into the checkout.
BUILD_DIR.mkdir(parents=True, exist_ok=True)
setup(
    version=project_version(),
    packages=["kpe"],
    package_dir={"kpe": "host/python/kpe"},
    package_data={"kpe": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("kpe._kpe", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD_DIR / "setuptools")}, "egg_info": {"egg_base": str(BUILD_DIR)}},
    zip_safe=False,
)
