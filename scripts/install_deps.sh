#!/usr/bin/env bash
# Install the Debian packages this workspace needs. Quiet and quick when they are already there.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config
  ros-base-dev catkin catkin-lint python3-catkin-pkg python3-rosdep2
  libnodeletlib-dev libnodeletlib-tools rosbash librostest-dev python3-rostest
  librosbag-dev python3-rosbag libtf2-ros-dev libtf2-geometry-msgs-dev
  ros-message-generation ros-message-runtime ros-std-msgs libstd-msgs-dev
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev
  libdiagnostic-msgs-dev python3-sensor-msgs python3-nav-msgs python3-geometry-msgs
  libceres-dev libopencv-dev libeigen3-dev libgeographiclib-dev libyaml-cpp-dev zlib1g-dev
  libgtest-dev googletest clang-format python3-venv
  python3-rospy python3-diagnostic-msgs python3-rostopic python3-rosnode
  rviz xvfb imagemagick xz-utils
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "[deps] installing ${#missing[@]} Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "[deps] done"
