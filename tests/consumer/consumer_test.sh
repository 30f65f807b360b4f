#!/usr/bin/env bash
# Installs the build into a scratch prefix, checks the layout, then builds a third-party
# project against it twice: with find_package(delone) and with pkg-config.
set -euo pipefail
trap 'echo "consumer_test: failed at line $LINENO: $BASH_COMMAND" >&2' ERR
build="$1" src="$2" mesh="$3"
p="$(mktemp -d)"
trap 'rm -rf "$p"' EXIT
cmake --install "$build" --prefix "$p/prefix" >/dev/null
P="$p/prefix"
for f in bin/delone lib/libdelone.so lib/libdelone.so.1 lib/delone/plugins/libdelone_measure.so \
         include/delone/delone.h include/delone/plugin.h include/delone/delone.hpp \
         lib/cmake/delone/deloneConfig.cmake lib/pkgconfig/delone.pc share/delone/blender/delone.zip; do
  [ -e "$P/$f" ] || { echo "missing $P/$f"; exit 1; }
done
dyn=$(objdump -p "$P/lib/libdelone.so")
grep -q "SONAME *libdelone.so.1" <<<"$dyn" || { echo "SONAME lacks the ABI major"; exit 1; }
# The installed CLI finds the installed plugins without any environment.
# (Outputs are captured before grep: grep -q exits early and pipefail would see SIGPIPE.)
out=$(env -u DELONE_PLUGIN_PATH "$P/bin/delone" ops)
grep -q measure.quality <<<"$out"
cmake -S "$src" -B "$p/consumer" -DCMAKE_PREFIX_PATH="$P" >/dev/null
cmake --build "$p/consumer" >/dev/null
out=$(LD_LIBRARY_PATH="$P/lib" "$p/consumer/consumer" "$mesh")
grep -q '"genus": 0' <<<"$out"
PKG_CONFIG_PATH="$P/lib/pkgconfig" c++ -std=c++17 "$src/consumer.cpp" -o "$p/pc_consumer" \
  $(PKG_CONFIG_PATH="$P/lib/pkgconfig" pkg-config --cflags --libs delone)
out=$(LD_LIBRARY_PATH="$P/lib" "$p/pc_consumer" "$mesh")
grep -q '"manifold": true' <<<"$out"
# A copy of the prefix elsewhere still works: nothing in it hard-codes the install path.
cp -a "$P" "$p/moved"
out=$(env -u DELONE_PLUGIN_PATH "$p/moved/bin/delone" ops)
grep -q measure.hausdorff <<<"$out"
echo "install.consumer: layout, SONAME, find_package, pkg-config and relocation OK"
