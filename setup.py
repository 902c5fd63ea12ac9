"""Installs the biped Python package (docs/PYTHON.md): the pure-Python files of
python/biped/ and the extension biped._biped, which CMake builds (BIPED_PYTHON).

    pip install --no-build-isolation .        # any environment with setuptools, numpy, pybind11-dev

The extension is taken from an existing build tree when BIPED_BUILD_DIR names
one (`make python` passes build/release, just built); otherwise CMake configures
and builds it in build/python for the interpreter running this script.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
VERSION = re.search(r"project\(biped VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)


def build_extension():
    """The path of _biped*.so, built by CMake when no BIPED_BUILD_DIR was given."""
    given = os.environ.get("BIPED_BUILD_DIR")
    build_dir = Path(given) if given else ROOT / "build/python"
    if not build_dir.is_absolute():
        build_dir = ROOT / build_dir
    if not given:
        cmd = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release", "-DBIPED_PYTHON=ON",
               "-DBIPED_BUILD_TESTS=OFF", "-DBIPED_BUILD_TOOLS=OFF", f"-DPython_EXECUTABLE={sys.executable}"]
        if shutil.which("ninja"):
            cmd += ["-G", "Ninja"]
        if shutil.which("ccache"):
            cmd += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        subprocess.check_call(cmd)
    subprocess.check_call(["cmake", "--build", str(build_dir), "--target", "_biped", "-j", str(os.cpu_count() or 2)])
    found = glob.glob(str(build_dir / "python/biped/_biped*.so"))
    if not found:
        sys.exit(f"setup.py: no _biped extension in {build_dir}/python/biped")
    return Path(found[0])


class BuildPyWithExtension(build_py):
    def run(self):
        super().run()
        target = Path(self.build_lib) / "biped"
        target.mkdir(parents=True, exist_ok=True)
        shutil.copy2(build_extension(), target)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # a platform wheel: it holds a compiled extension
        return True


setup(
    name="biped",
    version=VERSION,
    description="Planar 5-link biped robot under robust control (CTC, SMC, hybrid WNN-SMC): Python bindings",
    packages=["biped"],
    package_dir={"biped": "python/biped"},
    package_data={"biped": ["*.pyi", "py.typed"]},
    python_requires=">=3.9",
    install_requires=["numpy"],
    cmdclass={"build_py": BuildPyWithExtension},
    distclass=BinaryDistribution,
    options={"build": {"build_base": "build/setuptools"}, "egg_info": {"egg_base": "build/setuptools"}},
    zip_safe=False,
)
