"""Builds otaform._otaform with the project's CMake build and puts it into the package.

The build folder is $OTAFORM_BUILD_DIR, else build/ at the checkout's root; one that is not
configured yet is configured without the tests and benchmarks. Only the module's target is
built (nothing, when it is up to date).
"""

import os
import pathlib
import shutil
import subprocess

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent.parent
BUILD = pathlib.Path(os.environ.get("OTAFORM_BUILD_DIR", ROOT / "build")).resolve()


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if not (BUILD / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(BUILD),
                                   "-DCMAKE_BUILD_TYPE=Release", "-DOTAFORM_BUILD_TESTS=OFF",
                                   "-DOTAFORM_BUILD_BENCH=OFF"])
        subprocess.check_call(["cmake", "--build", str(BUILD), "--target", "_otaform", "-j",
                               str(os.cpu_count() or 2)])
        built = sorted((BUILD / "python" / "otaform").glob("_otaform*.so"))
        if not built:
            raise RuntimeError(f"no _otaform module in {BUILD / 'python' / 'otaform'}: are "
                               "pybind11-dev and python3-dev installed?")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    packages=["otaform"],
    ext_modules=[Extension("otaform._otaform", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD / "pip")},
             "egg_info": {"egg_base": str(BUILD / "pip")}},
)
