#!/usr/bin/env bash
# Installs what paper/build.sh needs beyond scripts/install_deps.sh: latexmk and pdflatex with
# the LaTeX packages reefmap.tex uses (booktabs, caption/subcaption, xcolor, graphicx, amsmath,
# hyperref, geometry: texlive-latex-base and texlive-latex-recommended), and pdfinfo/pdftoppm
# (poppler-utils) to count and look at the pages. Debian 12 packages; idempotent; run as root.
set -euo pipefail

if [ "$(id -u)" -ne 0 ]; then
  echo "install_paper_deps.sh: must run as root (it calls apt-get install)" >&2
  exit 1
fi
packages=(latexmk texlive-latex-base texlive-latex-recommended poppler-utils)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_paper_deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install_paper_deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
