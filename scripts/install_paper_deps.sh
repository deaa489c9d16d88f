#!/usr/bin/env bash
# Installs what paper/build.sh needs beyond scripts/install_deps.sh: latexmk and pdflatex with
# the LaTeX packages reefmap.tex uses (booktabs, caption/subcaption, xcolor, graphicx, amsmath,
# hyperref, geometry: texlive-latex-base and texlive-latex-recommended), and pdfinfo/pdftoppm
# (poppler-utils) to count and look at the pages. Debian 12 packages; idempotent; run as root.
set -euo pipefail

exec bash "$(dirname "$0")/apt_install_missing.sh" "$(basename "$0")" latexmk texlive-latex-base texlive-latex-recommended poppler-utils
