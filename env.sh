# Source me: `source env.sh`. Gives a shell where the workspace is on the path, `ros2 run`
# works, and DDS stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST).
# `make build` (or `make test` / `make walk`) creates .venv and ros2_ws/install first.
_qw_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export PYTHONUNBUFFERED=1
if [ -f "$_qw_root/.venv/bin/activate" ]; then
  # shellcheck disable=SC1091
  . "$_qw_root/.venv/bin/activate"
fi
if [ -f "$_qw_root/ros2_ws/install/local_setup.sh" ]; then
  # shellcheck disable=SC1091
  COLCON_CURRENT_PREFIX="$_qw_root/ros2_ws/install" . "$_qw_root/ros2_ws/install/local_setup.sh"
  unset COLCON_CURRENT_PREFIX
fi
# tools/: `quadruped` always; our minimal `ros2` only where no real ros2cli is installed
export PATH="$_qw_root/tools/bin:$PATH"
if ! command -v ros2 >/dev/null 2>&1; then
  export PATH="$_qw_root/tools/ros2cli:$PATH"
fi
unset _qw_root
