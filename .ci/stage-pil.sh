#!/usr/bin/env bash
# CI stage (issue 32): processor in the loop. Builds the controller firmware for the Cortex-M7 with
# Debian's toolchain (rustc-web, rust-web-src, rust-web-clippy, lld) and lints it; runs the paper's
# loop for 10 s with it in QEMU's mps2-an500 (qemu-system-arm) against the plant FMU and checks every
# recorded value against the in-process run of scenarios/paper-bstsmc.toml bit for bit; then the
# firmware's refusals of bad parameters, a new session without a reset, and a reset mid-run.
# Needs the FMUs (cargo run --release -p packaging). Prints its own time; exits non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
stamp() { echo "[pil] $* ($(( $(date +%s) - t0 )) s)"; }

need=()
command -v qemu-system-arm >/dev/null || need+=(qemu-system-arm)
[ -x /usr/bin/ld.lld ] || need+=(lld)
[ -x /usr/bin/rustc ] || need+=(rustc-web)
compgen -G "/usr/src/rustc-*/library/core" >/dev/null || need+=(rust-web-src)
[ -x /usr/bin/clippy-driver ] || need+=(rust-web-clippy)
if [ ${#need[@]} -gt 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi
stamp "tools: $(qemu-system-arm --version | head -1); $(/usr/bin/rustc --version)"

# Debian's toolchain throughout (PATH first: cargo clippy runs the clippy-driver next to it).
debian() { (cd pil-firmware && env -u RUSTUP_TOOLCHAIN RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 PATH="/usr/bin:$PATH" \
    nice -n 10 /usr/bin/cargo "$1" --release --locked --quiet "${@:2}"); }
debian build
debian clippy -- -D warnings
firmware=pil-firmware/target/thumbv7em-none-eabihf/release/pil-firmware
llvm-size "$firmware"
stamp "firmware built, clippy clean"

cargo build --release --quiet -p fmu-master
out=results/pil-ci
rm -rf "$out"
target/release/fmu-master run scenarios/paper-bstsmc.toml --stop-time 10 --out "$out/in-process" >/dev/null
PIL_FIRMWARE="$firmware" pil-firmware/pil-loop.sh scenarios/pil-bstsmc.toml --stop-time 10 --out "$out/qemu"
python3 pil-firmware/compare.py "$out/in-process/results.csv" "$out/qemu/results.csv"
stamp "10 s closed loop with the firmware in QEMU: bit-identical to the in-process run"

# Bad input, one firmware: a parameter it does not know, an enumeration out of range and a gain out of
# range are each refused by the firmware with ERROR, which fmu-master prints and exits 1 on; then the
# same firmware, not reset, runs a good session whose values are the in-process run's bit for bit.
port=5599
variant() { # name sed-expression
    sed -e "s#\.\./target/fmu#$PWD/target/fmu#" -e "s#127\.0\.0\.1:5555#127.0.0.1:$port#" -e "$2" \
        scenarios/pil-bstsmc.toml >"$out/$1.toml"
}
variant unknown 's/^controller = 1 .*/controller = 1\nmass = 12.0/'
variant enumeration 's/^controller = 1 .*/controller = 3/'
variant gain 's/^controller = 1 .*/controller = 1\nK1 = [-1.0, 2.0, 2.0, 5.0, 5.0, 5.0]/'
variant good 's/^controller = 1 .*/controller = 1/'
qemu-system-arm -M mps2-an500 -nographic -monitor none -semihosting-config enable=on,target=native \
    -icount shift=0 -kernel "$firmware" -serial "tcp:127.0.0.1:$port,server=on,wait=on" >"$out/qemu-faults.log" 2>&1 &
qemu=$!
trap 'kill $qemu 2>/dev/null || true' EXIT
expect_refusal() { # name text
    if target/release/fmu-master run "$out/$1.toml" --stop-time 0.1 --out "$out/$1" 2>"$out/$1.err" >/dev/null; then
        echo "error: the firmware accepted $1" >&2; exit 1
    fi
    grep -F "$2" "$out/$1.err" || { cat "$out/$1.err" >&2; echo "error: $1: no \"$2\"" >&2; exit 1; }
}
expect_refusal unknown 'parameter `mass` is not known to this firmware'
expect_refusal enumeration 'controller must be 1 (BSTSMC) or 2 (ABSTSMC)'
expect_refusal gain 'parameter K1[1] must be finite and > 0'
target/release/fmu-master run "$out/good.toml" --stop-time 1 --out "$out/good" >/dev/null
target/release/fmu-master run scenarios/paper-bstsmc.toml --stop-time 1 --out "$out/in-process-1s" >/dev/null
python3 pil-firmware/compare.py "$out/in-process-1s/results.csv" "$out/good/results.csv"
kill $qemu; wait $qemu 2>/dev/null || true
trap - EXIT
stamp "bad parameters refused by the firmware, then a good session on it without a reset"

# A board reset mid-run (QEMU's monitor: system_reset): the firmware boots again and announces it; the
# run ends with an error naming the unit and the time, and the rows before it are in results.csv.
qemu-system-arm -M mps2-an500 -nographic -semihosting-config enable=on,target=native \
    -icount shift=0 -kernel "$firmware" -serial "tcp:127.0.0.1:$port,server=on,wait=on" \
    -monitor "unix:$out/monitor.sock,server=on,wait=off" >"$out/qemu-reset.log" 2>&1 &
qemu=$!
trap 'kill $qemu 2>/dev/null || true' EXIT
# The whole 180 s, which takes minutes here: the reset 5 s after the start comes long before its end.
target/release/fmu-master run "$out/good.toml" --out "$out/reset" 2>"$out/reset.err" >/dev/null &
run=$!
sleep 5
python3 -c 'import socket, sys; s = socket.socket(socket.AF_UNIX); s.connect(sys.argv[1]); s.sendall(b"system_reset\n")' \
    "$out/monitor.sock"
if wait $run; then echo "error: the run went on after the board reset" >&2; exit 1; fi
grep -F "the board restarted during the session" "$out/reset.err" || { cat "$out/reset.err" >&2; exit 1; }
echo "rows kept: $(($(wc -l <"$out/reset/results.csv") - 1))"
kill $qemu; wait $qemu 2>/dev/null || true
trap - EXIT
stamp "a board reset mid-run ends the run with the unit and the time, rows kept"
