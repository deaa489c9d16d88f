#!/usr/bin/env bash
# Installs what the cluster sweep tests need (tests/cluster/, CTest label `cluster`): Slurm
# (slurm-wlm: slurmctld, slurmd, sbatch; munge for its authentication) and GNU parallel, from
# Debian 12. Not part of the main install (scripts/install_deps.sh): only the tests and users
# who try the sweep scripts on this machine need them. Idempotent; run as root.
set -euo pipefail

if [ "$(id -u)" -ne 0 ]; then
  echo "install_cluster_test_deps.sh: must run as root (it calls apt-get install)" >&2
  exit 1
fi
packages=(slurm-wlm munge parallel)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_cluster_test_deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install_cluster_test_deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
# The packages enable their daemons for systemd; the tests start their own on 127.0.0.1.
