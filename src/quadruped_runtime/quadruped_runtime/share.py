"""Files a package installs under share/<package>/, found through the ament index (no rclpy).

`colcon build` (with or without --symlink-install) installs the repository's `config/*.yaml`
into the share directory of the package whose node reads them (setup.py data_files), so a
node, the CLI and the tests find them from any folder, the way `ros2 launch` files do.
"""
from __future__ import annotations

from pathlib import Path


def share_file(package: str, *parts: str) -> Path:
    """share/<package>/<parts...> of the installed package; FileNotFoundError naming what is missing."""
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        path = Path(get_package_share_directory(package), *parts)
    except PackageNotFoundError:
        raise FileNotFoundError(f"package {package!r} is not installed (source the workspace: "
                                "`source env.sh`, or install/setup.bash)") from None
    if not path.exists():
        raise FileNotFoundError(f"{path}: not installed by package {package!r}")
    return path


def config_file(package: str, name: str) -> Path:
    """An installed parameter file: share/<package>/config/<name>."""
    return share_file(package, "config", name)
