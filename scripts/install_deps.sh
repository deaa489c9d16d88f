#!/usr/bin/env bash
# Installs every Debian 12 package reefmap needs to build, test and run.
# Idempotent; run as root. Set REEFMAP_NO_OPEN3D=1 to skip the optional Open3D peer.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ca-certificates ccache
  libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libpcl-dev
  libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev
  liboctomap-dev
  libembree-dev libtbb-dev
  libassimp-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev
)
if [ "${REEFMAP_NO_OPEN3D:-0}" != "1" ]; then
  packages+=(libopen3d-dev)
fi

bash "$(dirname "$0")/apt_install_missing.sh" install_deps.sh "${packages[@]}"
