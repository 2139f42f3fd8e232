#!/usr/bin/env bash
# The committed corpora: one archive per target, fuzz/corpus/TARGET.tar.gz (a tar of the minimised
# corpus's files, flat, named by their SHA-1 as libFuzzer names them, gzip-compressed). The replay tests
# (fuzz-targets/src/replay.rs) read the archives in memory; fuzz/campaign.sh unpacks them itself.
# Usage (from anywhere):
#   fuzz/corpus.sh unpack TARGET DIR   # the archive's files into DIR (created)
#   fuzz/corpus.sh pack TARGET DIR     # DIR's files (e.g. after `cargo fuzz cmin`) become the archive
#   fuzz/corpus.sh list                # each target's archive with its number of inputs
# `pack` is deterministic (names sorted, owner 0, mtime 0, gzip without a name or time): the same files
# give the same bytes, so re-packing an unchanged corpus changes nothing in git.
set -euo pipefail
corpus="$(cd "$(dirname "$0")" && pwd)/corpus"
case "${1:-}" in
unpack)
    [ $# -eq 3 ] || { echo "usage: $0 unpack TARGET DIR" >&2; exit 2; }
    mkdir -p "$3"
    tar -xzf "$corpus/$2.tar.gz" -C "$3"
    ;;
pack)
    [ $# -eq 3 ] || { echo "usage: $0 pack TARGET DIR" >&2; exit 2; }
    [ -d "$3" ] || { echo "$0: $3 is not a folder" >&2; exit 1; }
    tmp="$corpus/.$2.tar.gz.tmp"
    (cd "$3" && find . -maxdepth 1 -type f -printf '%P\n' | LC_ALL=C sort |
        tar --format=ustar --owner=0 --group=0 --numeric-owner --mtime=@0 --mode=0644 -cf - -T -) |
        gzip -n -9 > "$tmp"
    mv "$tmp" "$corpus/$2.tar.gz"
    echo "$corpus/$2.tar.gz: $(tar -tzf "$corpus/$2.tar.gz" | wc -l) inputs"
    ;;
list)
    for archive in "$corpus"/*.tar.gz; do
        echo "$(basename "$archive" .tar.gz) $(tar -tzf "$archive" | wc -l)"
    done
    ;;
*)
    echo "usage: $0 unpack TARGET DIR | pack TARGET DIR | list" >&2
    exit 2
    ;;
esac
