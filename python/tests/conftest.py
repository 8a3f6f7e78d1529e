import os
import sys

# The packages live in python/ (sweep_data, pure Python) and in the build tree (the compiled
# module `sweep`, build/python/sweep.*.so): make both importable without installing them.
# SWEEP_BUILD_DIR (ctest sets it) names the build tree; the default is <repo>/build.
_HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(_HERE, os.pardir, os.pardir))
BUILD_DIR = os.path.abspath(os.environ.get("SWEEP_BUILD_DIR", os.path.join(REPO, "build")))
sys.path.insert(0, os.path.join(REPO, "python"))
sys.path.insert(1, os.path.join(BUILD_DIR, "python"))
