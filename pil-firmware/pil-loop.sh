#!/usr/bin/env bash
# Processor in the loop, one command: builds the firmware, starts QEMU (mps2-an500, Cortex-M7) with
# its UART0 on the TCP port of the scenario's [units.NAME.serial] tcp = "127.0.0.1:PORT", runs
# `fmu-master run SCENARIO ARGS...`, then stops QEMU. The firmware's reports (boot, and per session
# its ticks, stack and heap) are QEMU's semihosting output, kept in OUT/qemu.log.
#
#   pil-firmware/pil-loop.sh scenarios/pil-bstsmc.toml [--out DIR] [--stop-time S] ...
#
# Needs: qemu-system-arm, Debian's rustc-web + rust-web-src and lld (docs/src/pil.md), and the FMUs
# and fmu-master built (cargo run --release -p packaging; cargo build --release -p fmu-master).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
scenario="${1:?usage: pil-loop.sh SCENARIO [fmu-master run arguments]}"
shift
out="results/$(basename "${scenario%.toml}")"
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    [[ "${args[$i]}" == --out ]] && out="${args[$((i + 1))]}"
done
port="$(sed -n 's/^tcp *= *"127\.0\.0\.1:\([0-9]*\)".*/\1/p' "$scenario" | head -1)"
[[ -n "$port" ]] || { echo "pil-loop: $scenario has no tcp = \"127.0.0.1:PORT\"" >&2; exit 2; }

firmware="${PIL_FIRMWARE:-}"
if [[ -z "$firmware" ]]; then
    (cd "$here" && RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 /usr/bin/cargo build --release --quiet)
    firmware="$here/target/thumbv7em-none-eabihf/release/pil-firmware"
fi
master="${FMU_MASTER:-$root/target/release/fmu-master}"

mkdir -p "$out"
# -icount shift=0: one instruction per ns of virtual time, so SysTick counts instructions (40 per tick
# at the board's 25 MHz) whatever the host's speed; wait=on: the firmware starts when the master connects.
qemu-system-arm -M mps2-an500 -nographic -monitor none \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -kernel "$firmware" -serial "tcp:127.0.0.1:$port,server=on,wait=on" \
    >"$out/qemu.log" 2>&1 &
qemu=$!
stop_qemu() {
    if kill -0 "$qemu" 2>/dev/null; then kill "$qemu"; fi
    wait "$qemu" 2>/dev/null || true
}
trap stop_qemu EXIT
status=0
"$master" run "$scenario" "$@" || status=$?
stop_qemu
trap - EXIT
sed 's/^/qemu: /' "$out/qemu.log" >&2
exit "$status"
