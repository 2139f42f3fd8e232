#!/usr/bin/env bash
# Builds the manual into docs/book/ (open docs/book/index.html): copies the paper's figures, which
# `fmu-master paper` writes into results/paper/, to docs/src/figures/ (not committed), then runs mdBook.
# Usage: docs/build.sh   (from anywhere; mdBook from `pip install -r docs/requirements.txt`)
set -euo pipefail
cd "$(dirname "$0")/.."
if ! ls results/paper/fig*.png >/dev/null 2>&1; then
    echo "docs/build.sh: no figures in results/paper/: running the paper first (cargo run --release -p fmu-master -- paper)"
    cargo run --release -p packaging && cargo run --release -p fmu-master -- paper
fi
mkdir -p docs/src/figures
cp results/paper/fig*.png docs/src/figures/
mdbook build docs
echo "the manual: $(pwd)/docs/book/index.html"
