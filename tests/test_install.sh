#!/bin/sh
# make install as the README does it, twice: each install's qcar.pc names
# its own PREFIX, and a program built with `pkg-config --cflags --libs qcar`
# (nothing else) runs without LD_LIBRARY_PATH and prints Table 1's modes.
#   test_install.sh MAKE BUILD "CC [FLAGS]"
make=$1 build=$2 cc=${3:-cc}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/qcar-install-XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install: FAILED: $*"; exit 1; }
for p in a b; do
	$make --no-print-directory install BUILD="$build" PREFIX="$tmp/$p" >"$tmp/log" 2>&1 ||
		fail "make install PREFIX=$tmp/$p: $(tail -n 1 "$tmp/log")"
done
grep -qx "prefix=$tmp/b" "$tmp/b/lib/pkgconfig/qcar.pc" ||
	fail "qcar.pc of PREFIX=$tmp/b says $(grep '^prefix=' "$tmp/b/lib/pkgconfig/qcar.pc")"
grep -q "$tmp/a" "$tmp/b/lib/pkgconfig/qcar.pc" && fail "qcar.pc of b names the earlier PREFIX a"
rm -rf "$tmp/a"   # the program must not lean on the first install
flags=$(PKG_CONFIG_PATH="$tmp/b/lib/pkgconfig" pkg-config --cflags --libs qcar) ||
	fail "pkg-config does not find qcar"
# shellcheck disable=SC2086
$cc examples/natfreq.c $flags -o "$tmp/natfreq" 2>"$tmp/log" || fail "cc: $(head -n 1 "$tmp/log")"
out=$(env -u LD_LIBRARY_PATH "$tmp/natfreq" 2>&1) || fail "natfreq: $out"
# The body and wheel-hop natural frequencies of Table 1 (qcar modes, and the
# hand-derived biquadratic of test_modes.c): 1.2725 Hz and 10.7754 Hz.
printf '%s\n' "$out" | grep -q '^body *1\.2725 Hz' || fail "natfreq printed: $out"
printf '%s\n' "$out" | grep -q '^wheel-hop *10\.7754 Hz' || fail "natfreq printed: $out"
echo "install: two prefixes, qcar.pc of each its own, a pkg-config build runs"
