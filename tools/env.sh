# Source this to get the workspace environment in a shell (bash):
#   source tools/env.sh
# It sources devel/setup.bash, puts the virtualenv first on PATH and keeps ROS logs
# inside the repository unless ROS_HOME is already set.
_ws_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
source "$_ws_root/devel/setup.bash"
export PATH="$_ws_root/.venv/bin:$PATH"
export ROS_HOME="${ROS_HOME:-$_ws_root/.ros_home}"
export ROS_IP="${ROS_IP:-127.0.0.1}"
export PYTHONDONTWRITEBYTECODE=1
mkdir -p "$ROS_HOME"
unset _ws_root
