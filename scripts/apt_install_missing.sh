#!/usr/bin/env bash
# Installs the Debian packages of a list that are not installed yet, with
# --no-install-recommends; the install scripts call it:
#   bash scripts/apt_install_missing.sh NAME PACKAGE...   (NAME prefixes the messages)
# Idempotent; run as root.
set -euo pipefail

name=$1
shift
if [ "$(id -u)" -ne 0 ]; then
  echo "$name: must run as root (it calls apt-get install)" >&2
  exit 1
fi
missing=()
for p in "$@"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "$name: all $# packages already installed"
  exit 0
fi
echo "$name: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
