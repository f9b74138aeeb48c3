"""pip install . : builds the vishist Python module with CMake (setuptools drives it; Debian 12 has no
scikit-build-core). VISHIST_CMAKE_BUILD_DIR reuses a configured CMake build tree (e.g. build) instead of a fresh one."""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("VISHIST_CMAKE_BUILD_DIR") or os.path.join(HERE, "build", "pip")
        build_dir = os.path.abspath(build_dir)
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", HERE, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DVISHIST_BUILD_TESTS=OFF", "-DVISHIST_BUILD_BENCH=OFF",
                                   "-DPython_EXECUTABLE=" + sys.executable])
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "_vishist", "-j", str(os.cpu_count() or 2)])
        built = os.path.join(build_dir, "python", "vishist")
        target = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(built):
            if name.startswith("_vishist") and name.endswith(".so"):
                shutil.copy2(os.path.join(built, name), os.path.join(target, os.path.basename(self.get_ext_filename(ext.name))))


setup(
    name="vishist",
    version="0.1.0",
    description="Visibility histograms for direct volume rendering, computed with OpenCL",
    package_dir={"": "python"},
    packages=["vishist"],
    ext_modules=[CMakeExtension("vishist._vishist")],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
