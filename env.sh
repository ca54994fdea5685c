# Source me: `source env.sh`. Gives a shell where the workspace is on the path, `ros2 run`
# works, and DDS stays on this machine: the project's Fast DDS profile (config/fastdds_loopback.xml:
# every socket on 127.0.0.1, discovery by unicast peers there), or ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
# where you chose a profile or an RMW of your own. A range you set yourself is kept.
# `make build` (or `make test` / `make walk`) creates .venv and ros2_ws/install first.
_qw_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
if [ -z "${ROS_AUTOMATIC_DISCOVERY_RANGE:-}" ]; then
  if [ -z "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ] && [ "${RMW_IMPLEMENTATION#rmw_fastrtps}" != "$RMW_IMPLEMENTATION" ]; then
    export FASTRTPS_DEFAULT_PROFILES_FILE="$_qw_root/config/fastdds_loopback.xml"
    export ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT     # discovery as the profile says, not rmw's own set-up
  else
    export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
  fi
fi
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
# the PyPI wheels' own ament index (std_msgs, rclpy, ... as /opt/ros/jazzy is on a stock install): after the
# workspace, so that ament_index_python and `ros2 pkg prefix` find the standard packages too
if [ -n "${VIRTUAL_ENV:-}" ] && [ -d "$VIRTUAL_ENV/share/ament_index" ]; then
  case ":${AMENT_PREFIX_PATH:-}:" in
    *":$VIRTUAL_ENV:"*) ;;
    *) export AMENT_PREFIX_PATH="${AMENT_PREFIX_PATH:+$AMENT_PREFIX_PATH:}$VIRTUAL_ENV" ;;
  esac
fi
# tools/: `quadruped` always; our minimal `ros2` only where no real ros2cli is installed
export PATH="$_qw_root/tools/bin:$PATH"
if ! command -v ros2 >/dev/null 2>&1; then
  export PATH="$_qw_root/tools/ros2cli:$PATH"
fi
unset _qw_root
