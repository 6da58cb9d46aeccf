#!/bin/sh
# Check qcar's build, test and run-time dependencies; on a Debian-family
# system install the missing ones with apt-get, elsewhere name them and stop.
set -u

missing=""
need() { # need PACKAGE TEST...
	pkg=$1; shift
	if ! "$@" >/dev/null 2>&1; then missing="$missing $pkg"; fi
}
have_header() { printf '#include <%s>\n' "$1" | ${CC:-cc} -E -x c - >/dev/null 2>&1; }
# The program links its numerical libraries statically (Makefile, PROGLIBS).
have_static() { f=$(${CC:-cc} -print-file-name="$1"); [ "$f" != "$1" ] && [ -e "$f" ]; }

need pkg-config        command -v pkg-config
need liblapacke-dev    have_header lapacke.h
need libfftw3-dev      have_header fftw3.h
need libinih-dev       have_header ini.h
need liblapack-dev     have_static liblapack.a
need libblas-dev       have_static libblas.a
need gfortran          have_static libgfortran.a
need libcriterion-dev  have_header criterion/criterion.h
need gnuplot-nox       command -v gnuplot

[ -z "$missing" ] && exit 0

echo "qcar: missing dependencies:$missing"
if ! command -v apt-get >/dev/null 2>&1; then
	echo "qcar: not a Debian-family system; install the equivalents of:$missing" >&2
	exit 1
fi
sudo=""
if [ "$(id -u)" != 0 ]; then
	if command -v sudo >/dev/null 2>&1; then sudo=sudo; else
		echo "qcar: need root or sudo to run: apt-get install$missing" >&2
		exit 1
	fi
fi
echo "qcar: running $sudo apt-get update"
$sudo apt-get update -q || exit 1
echo "qcar: running $sudo apt-get install -y$missing"
# shellcheck disable=SC2086
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q $missing || exit 1
