"""Every package.xml declares exactly the ROS packages its package imports, and the packages stand in the layers
the README's layout table draws (no import runs back up)."""
import ast
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGES = sorted(p.parent for p in SRC.glob("*/package.xml"))


def ros_packages() -> set:
    """Every ROS package this environment knows: the project's and those on the ament index."""
    names = {p.name for p in PACKAGES}
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        index = Path(prefix) / "share" / "ament_index" / "resource_index" / "packages"
        if index.is_dir():
            names.update(f.name for f in index.iterdir())
    return names


TYPE_NAME = re.compile(r"^/?([a-z][a-z0-9_]*)/(msg|srv|action)/[A-Z]\w*$")     # a type loaded by its name
ENTRY = re.compile(r"^([a-z][a-z0-9_]*)(\.[a-z0-9_]+)*:[A-Za-z_]\w*$")      # "package.module:attribute"


def imported(package: Path) -> set:
    """The top-level names the package's Python files import, at the top or inside functions, and the
    packages of the message types and entry points they load by name ("nav_msgs/msg/Odometry")."""
    names = set()
    for f in package.rglob("*.py"):
        if "__pycache__" in f.parts or f.name == "setup.py":
            continue
        for node in ast.walk(ast.parse(f.read_text(), str(f))):
            if isinstance(node, ast.Import):
                names.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
            elif isinstance(node, ast.Constant) and isinstance(node.value, str) and package.name != CONTRACTS:
                m = TYPE_NAME.match(node.value) or ENTRY.match(node.value)
                if m:
                    names.add(m.group(1))
    return names


def declared(package: Path) -> set:
    root = ET.parse(package / "package.xml").getroot()
    return {e.text.strip() for tag in ("depend", "exec_depend", "build_export_depend") for e in root.iter(tag)}


CONTRACTS = "quadruped_description"     # interface.py names the graph's types; the packages that load them declare them

PYTHON = [p for p in PACKAGES if (p / "setup.py").exists()]


@pytest.mark.parametrize("package", PYTHON, ids=[p.name for p in PYTHON])
def test_package_xml_declares_exactly_the_ros_packages_it_imports(package):
    ros = ros_packages()
    uses = {n for n in imported(package) if n in ros} - {package.name}
    says = {n for n in declared(package) if n in ros and not n.startswith("python3-")}
    assert uses - says == set(), f"{package.name}/package.xml lacks {sorted(uses - says)}"
    extra = says - uses
    assert extra == set(), f"{package.name}/package.xml declares {sorted(extra)}, which it never imports"


# The packages' layers, lowest first (README, "Layout"): a package imports only from layers below its own.
LAYERS = (("quadruped_msgs", "quadruped_description"),
          ("quadruped_runtime", "quadruped_ros2cli"),
          ("quadruped_sim", "leg_controller", "coordination", "perturbation", "quadruped_recorder", "quadruped_analysis"),
          ("tegotae_controller", "quadruped_view"),
          ("quadruped_runners",),
          ("quadruped_testing", "quadruped_experiments", "quadruped_bench"),
          ("quadruped_studies",),
          ("quadruped_trials",))


def test_every_package_has_a_layer_and_imports_only_from_below_it():
    layer = {name: i for i, names in enumerate(LAYERS) for name in names}
    assert {p.name for p in PACKAGES} == set(layer), "a package without a layer (LAYERS, README's layout)"
    upward = {p.name: sorted(n for n in imported(p) if n in layer and n != p.name and layer[n] >= layer[p.name])
              for p in PYTHON}
    assert {k: v for k, v in upward.items() if v} == {}


def test_no_standard_library_import_inside_a_function():
    """Imports inside functions are for what is slow or optional to load (matplotlib, Optuna, Dask, rclpy in a
    command that may not need it, one command's implementation in the CLI); the standard library is at the top."""
    import sys
    inside = []
    for f in sorted(SRC.rglob("*.py")):
        if "__pycache__" in f.parts:
            continue
        for fn in ast.walk(ast.parse(f.read_text(), str(f))):
            if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for n in ast.walk(fn):
                    names = [a.name for a in n.names] if isinstance(n, ast.Import) else \
                        [n.module] if isinstance(n, ast.ImportFrom) and n.level == 0 else []
                    if any(m.split(".")[0] in sys.stdlib_module_names for m in names):
                        inside.append(f"{f.relative_to(SRC)}:{n.lineno} {ast.unparse(n)}")
    assert inside == []
