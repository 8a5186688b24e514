"""Builds the lapdeform Python module with the project's CMake build (see pyproject.toml).

`pip install --no-build-isolation .` configures a Release build of the library and the
pybind11 extension in build/python-wheel and installs the package into the wheel.
"""
import os
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        destination = Path(self.get_ext_fullpath(ext.name)).resolve().parent.parent
        build = ROOT / "build" / "python-wheel"
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(
            ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
             "-DLAPDEFORM_BUILD_PYTHON=ON", "-DLAPDEFORM_BUILD_TESTS=OFF",
             "-DLAPDEFORM_BUILD_BENCH=OFF", "-DLAPDEFORM_BUILD_APPS=OFF",
             "-DLAPDEFORM_BUILD_RENDER=OFF", f"-DPython3_EXECUTABLE={sys.executable}",
             f"-DLAPDEFORM_PYTHON_INSTALL_DIR={destination}"],
            check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "lapdeform_python", "-j", jobs],
                       check=True)
        subprocess.run(["cmake", "--install", str(build), "--component", "python"], check=True)


setup(
    packages=[],
    ext_modules=[CMakeExtension("lapdeform._lapdeform")],
    cmdclass={"build_ext": CMakeBuild},
)
