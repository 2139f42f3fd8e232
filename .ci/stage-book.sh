#!/usr/bin/env bash
# CI stage (issue 33): the manual in docs/ against the repository. docs/check_book.py runs every ```sh
# and ```python block of the book in order (from the repository root, fmu-master = target/release's),
# compares the output the book quotes, checks its scenario and campaign snippets with `fmu-master check`,
# its links and the repository paths it names; then the book is built (docs/build.sh: mdBook 0.5.4 from
# docs/requirements.txt, which ./run-tests installs into .venv) and its Rust snippets tested
# (`mdbook test`). (`cargo doc` of the workspace is checked in ./run-tests right after clippy, where a broken
# intra-doc link fails in the first minutes, not the last.) Runs after
# every other stage: its quick start re-packages the FMUs for the host only.
# Prints its own time. Exits non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
t0=$(date +%s)
stamp() { echo "[book] $* ($(( $(date +%s) - t0 )) s)"; }

export PATH="$root/.venv/bin:$PATH"
mdbook --version
cargo build --release --quiet -p fmu-master
stamp "fmu-master built"
python docs/check_book.py
stamp "every block run, output, snippets, links and paths checked"
docs/build.sh
mdbook test docs
stamp "built (docs/book/) and its Rust snippets tested"
