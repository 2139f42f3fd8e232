#!/usr/bin/env bash
# Installs the cross toolchains of `cargo run --release -p packaging -- --platforms all` on Debian 12
# (root): Debian's Rust with its std sources (std is built from source for targets rustup cannot fetch),
# the MinGW-w64 linker (win64), llvm (llvm-lipo: the universal darwin64 dylib), Wine and qemu-user (to
# run the win64 and aarch64 builds here), the aarch64 cross compiler and sysroot (the aarch64
# fmu-master), and zig + cargo-zigbuild from PyPI into the workspace's .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross
          llvm wine64 qemu-user)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    [ "$(id -u)" = 0 ] || { echo "error: run as root to apt-get install ${missing[*]}" >&2; exit 1; }
    apt-get install -y -qq "${missing[@]}" >/dev/null || { apt-get update -qq && apt-get install -y -qq "${missing[@]}" >/dev/null; }
fi
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r packaging/requirements-cross.txt
echo "cross toolchains: $(/usr/bin/rustc --version), $(x86_64-w64-mingw32-gcc --version | head -1), zig $(.venv/bin/python -m ziglang version), $(.venv/bin/cargo-zigbuild --version)"
