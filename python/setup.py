"""Builds the pmtok wheel: CMake builds the extension (target pmtok_python), setuptools packages it.

PMTOK_BUILD_DIR names an existing, configured CMake build of this repository to reuse (nothing is
compiled again if it is up to date); otherwise a fresh Release build is made in the build tree.
PMTOK_SOURCE_DIR names the repository when this folder was copied elsewhere.
"""

import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = pathlib.Path(__file__).resolve().parent
SOURCE = pathlib.Path(os.environ.get("PMTOK_SOURCE_DIR", HERE.parent))


def version():
    text = (SOURCE / "CMakeLists.txt").read_text()
    return re.search(r"project\(pmtok VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("PMTOK_BUILD_DIR")
        if not build:
            build = os.path.join(os.path.abspath(self.build_temp), "cmake")
            subprocess.run(["cmake", "-S", str(SOURCE), "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                            "-DPMTOK_BUILD_TESTS=OFF", "-DPMTOK_BUILD_BENCH=OFF",
                            f"-DPython_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build, "--target", "pmtok_python", "-j", str(os.cpu_count() or 1)],
                       check=True)
        built = next((pathlib.Path(build) / "python" / "pmtok").glob("_pmtok*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(version=version(), ext_modules=[Extension("pmtok._pmtok", sources=[])], cmdclass={"build_ext": CMakeBuild})
