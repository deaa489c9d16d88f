#!/usr/bin/env bash
# Installs the Debian 12 packages of the hardening builds run by .ci/run after the main test
# suite: clang with its sanitizer and libFuzzer runtimes (libclang-rt-14-dev), llvm-symbolizer
# for readable sanitizer reports (llvm-14) and lld for fast links. Idempotent; run as root. The
# main build needs none of them.
set -euo pipefail

exec bash "$(dirname "$0")/apt_install_missing.sh" "$(basename "$0")" \
  clang-14 libclang-rt-14-dev llvm-14 lld-14
