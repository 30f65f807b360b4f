#!/usr/bin/env bash
# Compares libdelone.so with the committed ABI baseline (abidw XML, gzipped) using libabigail.
# abidiff's exit status is a bit field: 4 = ABI change, 8 = incompatible change; either fails.
# To bless a deliberate change (and bump DELONE_ABI_MINOR, or MAJOR for a break):
#   tests/abi/check_abidiff.sh build/lib/libdelone.so tests/abi/libdelone.abi.gz engine/include/delone --update
set -euo pipefail
lib="$1" baseline="$2" headers="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
if [ "${4:-}" = "--update" ]; then
  abidw --no-corpus-path --no-show-locs --drop-private-types --headers-dir "$headers" --out-file "$tmp/new.abi" "$lib"
  gzip -9 -n -c "$tmp/new.abi" >"$baseline"
  echo "baseline updated: $baseline"
  exit 0
fi
gunzip -c "$baseline" >"$tmp/baseline.abi"
set +e
abidiff --no-added-syms "$tmp/baseline.abi" "$lib"
rc=$?
set -e
if [ $(( rc & 12 )) -ne 0 ]; then
  echo "abidiff: libdelone.so's ABI differs from $baseline (exit $rc)" >&2
  exit 1
fi
if [ $(( rc & 3 )) -ne 0 ]; then
  echo "abidiff failed to run (exit $rc)" >&2
  exit 1
fi
echo "abidiff: ABI unchanged against $baseline"
