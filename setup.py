"""Build hook of `pip install .` (pyproject.toml): the compiled module stickslip._core is built by
the project's own CMake build (the library, then the pybind11 target stickslip_python), not by
setuptools' compiler, so the wheel has the same flags and code as `cmake --build`. The pure Python
files of python/stickslip (the API and the plot module) are packaged by setuptools as they are.

Environment:
  STICKSLIP_BUILD_DIR   an existing, configured build folder to build the module in (e.g. build/:
                        nothing is rebuilt that is up to date); default a fresh folder under
                        pip's temporary build directory (the whole library: minutes).
  STICKSLIP_NO_BUILD    with STICKSLIP_BUILD_DIR: take the module already built there, build
                        nothing (tests/pip_install.sh: the tests run beside that build, which must
                        not relink the module under them).
  CMAKE_BUILD_PARALLEL_LEVEL  parallel compile jobs (CMake's variable; default the core count).
"""
import glob
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.environ.get("STICKSLIP_BUILD_DIR")
        if build:
            build = os.path.abspath(build)
        else:
            build = os.path.join(os.path.abspath(self.build_temp), "cmake")
            # Only what the module needs: the library and the bindings (no CLI, tests, benchmarks).
            # The interpreter is this one (a venv's python is Debian's, with its numpy).
            subprocess.run(["cmake", "-S", HERE, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                            "-DSTICKSLIP_PYTHON=" + sys.executable, "-DSTICKSLIP_BUILD_TESTS=OFF",
                            "-DSTICKSLIP_BUILD_BENCH=OFF", "-DSTICKSLIP_BUILD_APPS=OFF", "-DSTICKSLIP_MPI=OFF"],
                           check=True)
        if not (os.environ.get("STICKSLIP_BUILD_DIR") and os.environ.get("STICKSLIP_NO_BUILD")):
            jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
            subprocess.run(["cmake", "--build", build, "--target", "stickslip_python", "-j", jobs], check=True)
        built = glob.glob(os.path.join(build, "python", "stickslip", "_core*.so"))
        if len(built) != 1:
            raise RuntimeError("stickslip: the build did not make python/stickslip/_core*.so in " + build)
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(built[0], target)


# setuptools' own build folders in build-pip/ (not build/, the CMake build folder of the README),
# its egg-info there too (not in python/).
os.makedirs(os.path.join(HERE, "build-pip"), exist_ok=True)
setup(ext_modules=[Extension("stickslip._core", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "build-pip"}})
