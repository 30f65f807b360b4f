#!/usr/bin/env sh
# Links Delone's MeshLab plugins (the .so files beside this script) into MeshLab's plugin folder,
# the one folder MeshLab scans. Usage:
#   install-into-meshlab.sh            link into /usr/lib/<arch>/meshlab/plugins (needs root)
#   install-into-meshlab.sh DIR        link into DIR (a private MeshLab prefix's plugin folder)
#   install-into-meshlab.sh --remove [DIR]   remove the links again
set -eu
here="$(cd "$(dirname "$0")" && pwd)"
remove=0
if [ "${1:-}" = "--remove" ]; then remove=1; shift; fi
arch="$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || gcc -print-multiarch 2>/dev/null || echo x86_64-linux-gnu)"
dir="${1:-/usr/lib/$arch/meshlab/plugins}"
[ -d "$dir" ] || { echo "install-into-meshlab: no MeshLab plugin folder $dir (apt-get install meshlab)" >&2; exit 1; }
for so in "$here"/libdelone_meshlab_*.so; do
  name="$(basename "$so")"
  if [ "$remove" -eq 1 ]; then
    rm -f "$dir/$name"
    echo "removed $dir/$name"
  else
    ln -sf "$so" "$dir/$name"
    echo "linked $dir/$name -> $so"
  fi
done
