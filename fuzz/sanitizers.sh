#!/usr/bin/env bash
# The sanitizer runs of the manual's Reliability chapter (docs/src/reliability.md) (not a CI stage: they rebuild the workspace twice).
#   asan:  the C-ABI tests (fmi2, fmu-plant, fmu-controller) and the master's FFI layer loading both
#          FMUs built with AddressSanitizer (fuzz-targets/tests/c_abi_loaded.rs), all under
#          -Zsanitizer=address on stable with RUSTC_BOOTSTRAP=1 (LeakSanitizer on).
#   ubsan: the C parts — the master's logger shim (master/src/fmu/logger.c) and the C test FMU
#          (cli/tests/fixtures/first_order.c) — compiled by clang with -fsanitize=undefined
#          -fno-sanitize-recover=all, through the tests that run them (cosim, fmu-master run_c_fmu,
#          campaign_sweep's FirstOrder campaigns).
# Usage (from the repository root, after `cargo run --release -p packaging`): fuzz/sanitizers.sh asan|ubsan
set -euo pipefail
cd "$(dirname "$0")/.."
WORK=${WORK:-/tmp/auv-fmu-sanitizers}
TARGET=x86_64-unknown-linux-gnu
export RUSTC_BOOTSTRAP=1
mkdir -p "$WORK"
case "${1:-}" in
asan)
    # -rdynamic: the ASan runtime is linked into the test executable; the ASan-built FMU libraries it
    # dlopens resolve their __asan_* symbols from it, which needs the executable to export them
    # (without it: "undefined symbol: __asan_option_detect_stack_use_after_return").
    export RUSTFLAGS="-Zsanitizer=address -Cforce-frame-pointers=yes -Clink-arg=-rdynamic"
    export CARGO_TARGET_DIR="$WORK/asan-target"
    nice -n 10 cargo test -j2 --target $TARGET -p fmi2 -p fmu-plant -p fmu-controller --tests
    # Both FMUs with their cdylibs built under ASan, loaded by cosim's dlopen layer in an ASan test.
    nice -n 10 cargo build -j2 --target $TARGET -p fmu-plant -p fmu-controller --lib
    rm -rf "$WORK/fmu" && mkdir -p "$WORK/fmu"
    for name in AuvPlant AuvController; do
        lib=$(echo "$name" | sed 's/Auv/fmu_/; s/Plant/plant/; s/Controller/controller/')
        cp target/fmu/$name.fmu "$WORK/fmu/$name.fmu"
        mkdir -p "$WORK/stage/binaries/linux64"
        cp "$CARGO_TARGET_DIR/$TARGET/debug/lib$lib.so" "$WORK/stage/binaries/linux64/$name.so"
        (cd "$WORK/stage" && zip -q "$WORK/fmu/$name.fmu" binaries/linux64/$name.so)
        rm -rf "$WORK/stage"
    done
    FUZZ_FMU_DIR="$WORK/fmu" nice -n 10 cargo test -j2 --target $TARGET -p fuzz-targets \
        --test c_abi_loaded --test c_abi_plant --test c_abi_controller -- --nocapture
    ;;
ubsan)
    rt=$(dirname "$(clang -print-file-name=libclang_rt.ubsan_standalone-x86_64.so)")
    cat > "$WORK/ubsan-cc" <<CC
#!/bin/sh
exec clang -fsanitize=undefined -fno-sanitize-recover=all -shared-libsan "\$@"
CC
    chmod +x "$WORK/ubsan-cc"
    export CC="$WORK/ubsan-cc" CC_$(echo $TARGET | tr - _)="$WORK/ubsan-cc"
    export RUSTFLAGS="-Clink-arg=-L$rt -Clink-arg=-lclang_rt.ubsan_standalone-x86_64 -Clink-arg=-Wl,-rpath,$rt"
    export CARGO_TARGET_DIR="$WORK/ubsan-target"
    nice -n 10 cargo test -j2 --target $TARGET -p cosim
    nice -n 10 cargo test -j2 --target $TARGET -p fmu-master --test run_c_fmu \
        --test campaign_sweep --test scenario_validation
    # The logger shim and the C FMU really carry the checks.
    nm "$CARGO_TARGET_DIR/$TARGET/debug/fmu-master" | grep __ubsan_handle >/dev/null
    ;;
*)
    echo "usage: $0 asan|ubsan" >&2
    exit 2
    ;;
esac
echo "$1: clean"
