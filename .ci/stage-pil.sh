#!/usr/bin/env bash
# CI stage (issue 32): processor in the loop. Builds the controller firmware for the Cortex-M7 with
# Debian's rustc (rustc-web, rust-web-src) and lld, runs the paper's loop for 10 s with it in QEMU's
# mps2-an500 (qemu-system-arm) against the plant FMU, and checks every recorded value against the
# in-process run of scenarios/paper-bstsmc.toml bit for bit. Needs the FMUs (cargo run --release -p
# packaging) and fmu-master (release). Prints its own time; exits non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
stamp() { echo "[pil] $* ($(( $(date +%s) - t0 )) s)"; }

need=()
command -v qemu-system-arm >/dev/null || need+=(qemu-system-arm)
[ -x /usr/bin/ld.lld ] || need+=(lld)
[ -x /usr/bin/rustc ] || need+=(rustc-web)
compgen -G "/usr/src/rustc-*/library/core" >/dev/null || need+=(rust-web-src)
if [ ${#need[@]} -gt 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi
stamp "tools: $(qemu-system-arm --version | head -1); $(/usr/bin/rustc --version)"

(cd pil-firmware && env -u RUSTUP_TOOLCHAIN RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
    nice -n 10 /usr/bin/cargo build --release --locked --quiet)
firmware=pil-firmware/target/thumbv7em-none-eabihf/release/pil-firmware
llvm-size "$firmware"
stamp "firmware built"

cargo build --release --quiet -p fmu-master
out=results/pil-ci
rm -rf "$out"
target/release/fmu-master run scenarios/paper-bstsmc.toml --stop-time 10 --out "$out/in-process" >/dev/null
PIL_FIRMWARE="$firmware" pil-firmware/pil-loop.sh scenarios/pil-bstsmc.toml --stop-time 10 --out "$out/qemu"
python3 pil-firmware/compare.py "$out/in-process/results.csv" "$out/qemu/results.csv"
stamp "10 s closed loop with the firmware in QEMU: bit-identical to the in-process run"
