#!/usr/bin/env bash
# Fetches the exact source of the installed Debian `meshlab` package (Debian patches applied)
# into .deps/meshlab-source, which the MeshLab host plugins build against. The system's apt
# configuration is left alone: a private source list and private list state are used.
# Idempotent: a source already fetched for the installed version is kept.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
dest="$here/.deps/meshlab-source"
version="$(dpkg-query -W -f='${Version}' meshlab 2>/dev/null || true)"
if [ -z "$version" ]; then
  echo "fetch-meshlab-source: the meshlab package is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
if [ -f "$dest/.delone-version" ] && [ "$(cat "$dest/.delone-version")" = "$version" ]; then
  exit 0
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/lists/partial"
# The machine's own Debian mirror (a CI machine may have its own), else deb.debian.org.
mirror="$(grep -hs '^URIs:' /etc/apt/sources.list.d/*.sources | awk '{print $2}' | grep -v security | head -n 1 || true)"
[ -n "$mirror" ] || mirror="$(grep -hs '^deb ' /etc/apt/sources.list | awk '{print $2}' | grep -v security | head -n 1 || true)"
[ -n "$mirror" ] || mirror="http://deb.debian.org/debian"
codename="$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")"
printf 'deb-src %s %s main\ndeb-src %s %s-updates main\n' "$mirror" "$codename" "$mirror" "$codename" > "$work/sources.list"
apt_opts=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/dev/null" -o "APT::Sandbox::User=root"
  -o "Dir::State::Lists=$work/lists")
echo "fetch-meshlab-source: downloading the source of meshlab $version"
apt-get "${apt_opts[@]}" update -qq
(cd "$work" && apt-get "${apt_opts[@]}" source --download-only "meshlab=$version" >/dev/null 2>&1)
dsc="$(ls "$work"/meshlab_*.dsc)"
dpkg-source --no-check -x "$dsc" "$work/src" >/dev/null
test -f "$work/src/src/common/interfaces.h" || { echo "fetch-meshlab-source: no src/common/interfaces.h in $dsc" >&2; exit 1; }
rm -rf "$dest"
mkdir -p "$dest"
# Only what a plugin builds against: MeshLab's common library headers and vcglib.
mv "$work/src/src" "$dest/src"
mv "$work/src/vcglib" "$dest/vcglib"
echo "$version" > "$dest/.delone-version"
