# Sourced by the entry-point scripts (demo, robustness, bench): the one place that says how a
# script finds Debian's python3, enters the workspace and refuses a missing dive.
# ROOT: the repository. catkin and the ROS tools need Debian's python3 (with catkin_pkg), not
# whatever is first on PATH.
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export PATH=/usr/bin:/bin:$PATH

# source_ws WS_DIR: the workspace's environment (its setup.bash reads unset variables).
source_ws() {
  set +u
  # shellcheck disable=SC1091
  source "$1/devel/setup.bash"
  set -u
}

# require_dive TAG DIVE_DIR HINT: exit 1 with a message naming the folder unless it is a dive.
require_dive() {
  if [ ! -f "$2/meta.json" ]; then
    echo "[$1] no dive at $2 ($3)" >&2
    exit 1
  fi
}
