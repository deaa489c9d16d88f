#!/usr/bin/env bash
# Installs what the cluster sweep tests need (tests/cluster/, CTest label `cluster`): Slurm
# (slurm-wlm: slurmctld, slurmd, sbatch; munge for its authentication) and GNU parallel, from
# Debian 12. Not part of the main install (scripts/install_deps.sh): only the tests and users
# who try the sweep scripts on this machine need them. Idempotent; run as root.
set -euo pipefail

# The packages enable their daemons for systemd; the tests start their own on 127.0.0.1.
exec bash "$(dirname "$0")/apt_install_missing.sh" "$(basename "$0")" slurm-wlm munge parallel
