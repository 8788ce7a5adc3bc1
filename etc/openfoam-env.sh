# Sourced (bash). Points wmake at the OpenFOAM v1912 source tree that
# etc/bootstrap-openfoam.sh unpacks into the cache, while every binary and
# library comes from Debian's openfoam/libopenfoam packages in /usr.
: "${GF_ROOT:?GF_ROOT must be set to the top directory of the suite}"
GF_CACHE="${GF_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/granular-suite}"
GF_FOAM_SRC="$GF_CACHE/openfoam-OpenFOAM-v1912.200626"
export GF_CACHE GF_FOAM_SRC

export WM_PROJECT=OpenFOAM
export WM_PROJECT_VERSION=v1912
export WM_PROJECT_DIR="$GF_FOAM_SRC"
# without the source tree (another user, who runs cases but does not
# build), OpenFOAM's etc files come from Debian's package
[ -d "$GF_FOAM_SRC/etc" ] || export WM_PROJECT_DIR=/usr/share/openfoam
export WM_DIR="$GF_FOAM_SRC/wmake"
export WM_ARCH=linux64
export WM_COMPILER=Gcc
export WM_COMPILER_TYPE=system
export WM_COMPILER_LIB_ARCH=64
export WM_COMPILE_OPTION=Opt
export WM_LABEL_SIZE=32
export WM_LABEL_OPTION=Int32
export WM_PRECISION_OPTION=DP
export WM_OPTIONS=linux64GccDPInt32Opt
export WM_MPLIB=SYSTEMOPENMPI
export WM_NCOMPPROCS="${WM_NCOMPPROCS:-$(nproc)}"
export FOAM_MPI=openmpi-system
export MPI_ARCH_PATH=/usr/lib/x86_64-linux-gnu/openmpi
export FOAM_SRC="$GF_FOAM_SRC/src"
export FOAM_ETC=/usr/share/openfoam/etc
export FOAM_LIBBIN=/usr/lib
export FOAM_APPBIN=/usr/bin
export FOAM_EXT_LIBBIN=/usr/lib
export FOAM_USER_APPBIN="$GF_ROOT/platforms/bin"
export FOAM_USER_LIBBIN="$GF_ROOT/platforms/lib"
export WM_PROJECT_USER_DIR="$GF_ROOT/platforms"
case ":$PATH:" in *":$WM_DIR:"*) ;; *) export PATH="$WM_DIR:$FOAM_USER_APPBIN:$PATH" ;; esac
case ":${LD_LIBRARY_PATH:-}:" in
*":$FOAM_USER_LIBBIN:"*) ;;
*) export LD_LIBRARY_PATH="$FOAM_USER_LIBBIN:/usr/lib/openmpi-system${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" ;;
esac
