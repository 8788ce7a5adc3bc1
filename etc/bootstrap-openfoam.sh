#!/bin/bash
# Obtain OpenFOAM v1912 headers and wmake matching Debian's libopenfoam, into
# a cache outside the repository. Idempotent: a stamp file skips finished work.
set -euo pipefail
GF_ROOT="${GF_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
export GF_ROOT
. "$GF_ROOT/etc/openfoam-env.sh"

stamp="$GF_CACHE/openfoam-headers.stamp"
libs="OpenFOAM OSspecific/POSIX finiteVolume meshTools fileFormats surfMesh Pstream/mpi dynamicMesh"
want="v1912.200626 $libs"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] && [ -x "$WM_PROJECT_DIR/platforms/tools/linux64Gcc/wmkdepend" ]; then
    exit 0
fi

mkdir -p "$GF_CACHE/dl"
cd "$GF_CACHE/dl"
if ! ls openfoam_1912.200626*.orig.tar.* >/dev/null 2>&1; then
    if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/ 2>/dev/null ||
        ! apt-cache showsrc openfoam >/dev/null 2>&1; then
        if [ "$(id -u)" != 0 ]; then
            echo "bootstrap-openfoam: need a deb-src entry for bookworm main (run Allwmake as root once)" >&2
            exit 1
        fi
        cat >/etc/apt/sources.list.d/granular-suite-src.sources <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
        apt-get update -qq
    fi
    echo "bootstrap-openfoam: downloading the openfoam source package"
    apt-get source --download-only openfoam 2>&1 | grep -v "^W: Download is performed unsandboxed" || true
fi

if [ ! -d "$GF_FOAM_SRC/src/OpenFOAM" ]; then
    echo "bootstrap-openfoam: unpacking into $GF_CACHE"
    tar xjf openfoam_1912.200626.orig.tar.bz2 -C "$GF_CACHE"
    mkdir -p "$GF_CACHE/debian-pkg"
    tar xJf openfoam_1912.200626-1.debian.tar.xz -C "$GF_CACHE/debian-pkg"
    (cd "$GF_FOAM_SRC" && while read -r p; do
        case "$p" in "" | \#*) continue ;; esac
        patch -p1 -N -s <"$GF_CACHE/debian-pkg/debian/patches/$p"
    done <"$GF_CACHE/debian-pkg/debian/patches/series")
fi

# openfoam-env.sh pointed at Debian's etc while the tree was absent
export WM_PROJECT_DIR="$GF_FOAM_SRC"
echo "bootstrap-openfoam: building wmake"
(cd "$WM_DIR/src" && make -s >/dev/null)
for l in $libs; do
    (cd "$FOAM_SRC/$l" && wmakeLnInclude -u . >/dev/null 2>&1)
done
echo "$want" >"$stamp"
echo "bootstrap-openfoam: headers ready in $GF_FOAM_SRC"
