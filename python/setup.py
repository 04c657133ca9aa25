"""Installs the formbench package built by CMake (the C++ extension is never compiled here).

Run it on the package folder of a CMake build tree, offline:

    /usr/bin/python3 -m venv --system-site-packages /tmp/fb-venv
    /tmp/fb-venv/bin/pip install --no-index --no-build-isolation build/python

build/python holds formbench/_core*.so next to the pure-Python files (CMake copies them there).
From the source folder python/, the extension is taken from ../build/python/formbench (or from
$FORMBENCH_BUILD_DIR/python/formbench), so `pip install ... ./python` works after `make build`.
"""

import glob
import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))


def find_extension():
    candidates = [os.path.join(HERE, "formbench")]
    build = os.environ.get("FORMBENCH_BUILD_DIR")
    if build:
        candidates.insert(0, os.path.join(build, "python", "formbench"))
    candidates.append(os.path.join(HERE, "..", "build", "python", "formbench"))
    for c in candidates:
        found = glob.glob(os.path.join(c, "_core*.so"))
        if found:
            return found[0]
    raise SystemExit("formbench: no built extension _core*.so found; run `make build` first "
                     "(searched " + ", ".join(candidates) + ")")


class BuildPyWithExtension(build_py):
    def run(self):
        super().run()
        ext = find_extension()
        target = os.path.join(self.build_lib, "formbench", os.path.basename(ext))
        self.mkpath(os.path.dirname(target))
        shutil.copy2(ext, target)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(
    name="formbench",
    version="0.1.0",
    description="Load-bearing robot formations: exact MILP, baselines, VMAS replica (bindings)",
    packages=["formbench"],
    package_data={"formbench": ["__init__.pyi", "py.typed"]},
    python_requires=">=3.9",
    install_requires=[],  # numpy comes from the system (Debian python3-numpy)
    cmdclass={"build_py": BuildPyWithExtension},
    distclass=BinaryDistribution,
    zip_safe=False,
)
