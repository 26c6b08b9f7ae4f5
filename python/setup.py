"""setuptools front end of the layerlens package: the extension comes from the project's CMake
build (the same static libraries as the `layerlens` command), the pure-Python modules from
python/layerlens, the presets from presets/. Environment:

  LAYERLENS_PIP_BUILD  CMake build folder (default: python/build-pip), kept between runs; one that
                       is already configured (e.g. the project's build/) is built as it is
  LAYERLENS_JOBS       parallel compile jobs (default: all cores)
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def project_version() -> str:
    m = re.search(r"project\(LayerLens VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text())
    return m.group(1) if m else "0"


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(os.environ.get("LAYERLENS_PIP_BUILD", HERE / "build-pip")).resolve()
        cfg = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
               f"-DPython3_EXECUTABLE={sys.executable}", "-DLAYERLENS_PYTHON=ON", "-DLAYERLENS_TESTS=OFF",
               "-DLAYERLENS_BENCH=OFF", "-DLAYERLENS_VIEWER=OFF", "-DLAYERLENS_CUDA=OFF"]
        if shutil.which("ninja"):
            cfg += ["-G", "Ninja"]
        if shutil.which("ccache"):
            cfg += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache", "-DCMAKE_C_COMPILER_LAUNCHER=ccache"]
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(cfg)
        jobs = os.environ.get("LAYERLENS_JOBS", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "--build", str(build), "--target", "ll_python", "-j", jobs])
        built = build / "python" / "layerlens"
        so = next(built.glob("_layerlens*.so"))
        dest = Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(so, dest)
        shutil.copytree(ROOT / "presets", dest.parent / "presets", dirs_exist_ok=True)


setup(
    version=project_version(),
    packages=["layerlens"],
    package_data={"layerlens": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("layerlens._layerlens", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
