#!/usr/bin/env bash
# Installs every Debian 12 package reefmap needs to build, test and run.
# Idempotent; run as root. Set REEFMAP_NO_OPEN3D=1 to skip the optional Open3D peer.
set -euo pipefail

if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps.sh: must run as root (it calls apt-get install)" >&2
  exit 1
fi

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

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install_deps.sh: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
