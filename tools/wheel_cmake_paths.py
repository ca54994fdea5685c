"""Point the ROS wheels' exported CMake files at this interpreter (run by `make` after pip install).

The ros-jazzy-* wheels were built in a manylinux container: about twenty of their exported CMake files
(share/*/cmake/export_*__rosidl_generator_pyExport.cmake) name that container's Python and numpy include
folders (/opt/python/cp311-cp311/...). CMake's generate step refuses an imported target whose include
folder does not exist, so an interface package (tf2_msgs, quadruped_msgs) cannot be built against the
wheels until those paths name this venv's interpreter and numpy. Idempotent; prints what it changed.
"""
from __future__ import annotations

import re
import sys
import sysconfig
from pathlib import Path

import numpy

BUILDER = re.compile(r"/opt/python/cp3\d+-cp3\d+/(include/python3\.\d+|lib/python3\.\d+/site-packages/numpy/_core/include)")


def fix(prefix: Path) -> int:
    python_include, numpy_include = sysconfig.get_paths()["include"], numpy.get_include()
    changed = 0
    for f in sorted(prefix.glob("share/*/cmake/*.cmake")):
        text = f.read_text()
        new = BUILDER.sub(lambda m: numpy_include if "numpy" in m.group(1) else python_include, text)
        if new != text:
            f.write_text(new)
            changed += 1
    return changed


if __name__ == "__main__":
    n = fix(Path(sys.prefix))
    print(f"wheel CMake exports: {n} file(s) now name {sysconfig.get_paths()['include']} and numpy's include folder")
