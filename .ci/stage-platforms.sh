#!/usr/bin/env bash
# CI stage (issue 20): both FMUs (and the .ssp) with binaries for win64, linux64 and aarch64-linux (glibc <= 2.17),
# darwin64 (universal); then the paper's closed loop run by a linux64 fmu-master, a
# win64 fmu-master under Wine and an aarch64 fmu-master under qemu-user, each with its platform's FMU
# binaries: the three results.csv must be byte-identical. The FMI 3.0 archives (issue 31) come from the
# same build: their binaries must be the FMI 2.0 archives' (darwin64's split into x86_64-darwin and
# aarch64-darwin by packaging), and the loop through them on each platform must give the same bytes again.
# Prints its own time. Exits non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
t0=$(date +%s)
stamp() { echo "[platforms] $* ($(( $(date +%s) - t0 )) s)"; }

packaging/install-cross.sh
export PATH="$root/.venv/bin:$PATH"
stamp "toolchains installed"

# The FMUs for every platform (packaging checks the exports of every image, linux64's and aarch64-linux's glibc <= 2.17 and
# darwin64's @rpath install names; a missing toolchain is an error).
nice -n 10 cargo run --release --quiet -p packaging -- --platforms all
for fmu in target/fmu/AuvPlant.fmu target/fmu/AuvController.fmu; do
    id=$(basename "$fmu" .fmu)
    listing=$(unzip -Z1 "$fmu" | grep '^binaries/' | sort | tr '\n' ' ')
    want="binaries/aarch64-linux/$id.so binaries/darwin64/$id.dylib binaries/linux64/$id.so binaries/win64/$id.dll "
    [ "$listing" = "$want" ] || { echo "error: $fmu holds [$listing], expected [$want]" >&2; exit 1; }
    unzip -Z1 target/ssp/AuvClosedLoop.ssp | grep -x "resources/$id.fmu" >/dev/null \
        || { echo "error: the .ssp does not carry $id.fmu" >&2; exit 1; }
done
for id in AuvPlant AuvController; do
    fmu3=target/fmu/$id-fmi3.fmu
    listing=$(unzip -Z1 "$fmu3" | grep '^binaries/' | sort | tr '\n' ' ')
    want="binaries/aarch64-darwin/$id.dylib binaries/aarch64-linux/$id.so binaries/x86_64-darwin/$id.dylib binaries/x86_64-linux/$id.so binaries/x86_64-windows/$id.dll "
    [ "$listing" = "$want" ] || { echo "error: $fmu3 holds [$listing], expected [$want]" >&2; exit 1; }
    for pair in linux64/$id.so:x86_64-linux/$id.so win64/$id.dll:x86_64-windows/$id.dll aarch64-linux/$id.so:aarch64-linux/$id.so; do
        cmp <(unzip -p "target/fmu/$id.fmu" "binaries/${pair%%:*}") <(unzip -p "$fmu3" "binaries/${pair##*:}") \
            || { echo "error: $fmu3 binaries/${pair##*:} is not $id.fmu's binaries/${pair%%:*}" >&2; exit 1; }
    done
done
stamp "FMUs for win64, linux64, darwin64, aarch64-linux (FMI 2.0), and the FMI 3.0 archives from the same binaries"

# fmu-master for win64 and aarch64: Debian's Rust, std built from source, side by side (each in its own
# target directory), in the `ci` profile at opt-level 1 (these masters run the test, they do not ship; the
# FMU binaries they load, which compute every value of results.csv, are the release ones packed above, and
# Rust's floating point does not depend on the optimisation level), and without the feature `study` (the
# generic master: `run` is all this stage asks of them; the campaign stack's parquet and plotting crates
# are most of the build).
cross() { # target linker
    local var="CARGO_TARGET_$(echo "$1" | tr 'a-z.-' 'A-Z__')_LINKER"
    env -u RUSTUP_TOOLCHAIN RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR="$root/target/cross-master/$1" CARGO_PROFILE_CI_OPT_LEVEL=1 \
        "$var=$2" "CC_$(echo "$1" | tr '.-' '__')=$2" \
        nice -n 10 /usr/bin/cargo build --quiet --profile ci -Zbuild-std=std,panic_abort --target "$1" -p fmu-master --no-default-features
}
cross x86_64-win7-windows-gnu x86_64-w64-mingw32-gcc & win_build=$!
cross aarch64-unknown-linux-gnu aarch64-linux-gnu-gcc & arm_build=$!
nice -n 10 cargo build --release --quiet -p fmu-master
wait $win_build || { echo "error: the win64 fmu-master did not build" >&2; exit 1; }
wait $arm_build || { echo "error: the aarch64 fmu-master did not build" >&2; exit 1; }
stamp "fmu-master for win64 and aarch64 (and linux64)"

# The paper loop (ABSTSMC) with each platform's binaries.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/scenarios"
cp target/fmu/AuvPlant.fmu target/fmu/AuvController.fmu target/fmu/AuvPlant-fmi3.fmu target/fmu/AuvController-fmi3.fmu "$work/"
sed 's#"../target/fmu/#"../#' scenarios/paper-abstsmc.toml > "$work/scenarios/paper-abstsmc.toml"
sed 's#"../target/fmu/\(Auv[A-Za-z]*\)\.fmu"#"../\1-fmi3.fmu"#' scenarios/paper-abstsmc.toml > "$work/scenarios/paper-abstsmc-fmi3.toml"
grep -q 'AuvPlant-fmi3.fmu' "$work/scenarios/paper-abstsmc-fmi3.toml" || { echo "error: the FMI 3.0 scenario names no FMI 3.0 FMU" >&2; exit 1; }
scenario="$work/scenarios/paper-abstsmc.toml"
target/release/fmu-master run "$scenario" --out "$work/linux64" >/dev/null
target/release/fmu-master run "$work/scenarios/paper-abstsmc-fmi3.toml" --out "$work/linux64-fmi3" >/dev/null
stamp "linux64 loops (FMI 2.0, FMI 3.0)"
export WINEPREFIX="$root/target/wine" WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="  # no Mono/Gecko prompts in a headless prefix
win_master="$root/target/cross-master/x86_64-win7-windows-gnu/x86_64-win7-windows-gnu/ci/fmu-master.exe"
(cd "$work" && wine "$win_master" run scenarios/paper-abstsmc.toml --out win64 >/dev/null)
(cd "$work" && wine "$win_master" run scenarios/paper-abstsmc-fmi3.toml --out win64-fmi3 >/dev/null)
stamp "win64 loop (Wine $(wine --version))"
arm_master=target/cross-master/aarch64-unknown-linux-gnu/aarch64-unknown-linux-gnu/ci/fmu-master
qemu-aarch64 -L /usr/aarch64-linux-gnu "$arm_master" run "$scenario" --out "$work/aarch64" >/dev/null
qemu-aarch64 -L /usr/aarch64-linux-gnu "$arm_master" run "$work/scenarios/paper-abstsmc-fmi3.toml" --out "$work/aarch64-fmi3" >/dev/null
stamp "aarch64 loop ($(qemu-aarch64 --version | head -1))"
for p in win64 aarch64 linux64-fmi3 win64-fmi3 aarch64-fmi3; do
    cmp "$work/linux64/results.csv" "$work/$p/results.csv" \
        || { echo "error: results.csv from $p differs from linux64's" >&2; exit 1; }
done
echo "results.csv byte-identical from linux64, win64 (Wine) and aarch64 (qemu), through FMI 2.0 and FMI 3.0: $(sha256sum < "$work/linux64/results.csv" | cut -c1-16), $(wc -l < "$work/linux64/results.csv") lines"
stamp "stage-platforms done"
