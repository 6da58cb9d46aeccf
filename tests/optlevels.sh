#!/bin/sh
# Determinism across optimisation levels: the -O2 build (A) and the -O0
# build (B) must print byte-identical output, digit for digit, on every
# row; a command is covered by adding rows.  Bound used: none -- every row,
# modes, bode, pulse, fft and paper alike, must agree byte for byte (the
# Makefile compiles with -ffp-contract=off, gcc 12 at the x86-64 baseline
# emits no FMA at either level, and FFTW plans with FFTW_ESTIMATE are the
# same in both; doc/testing.md).  Should a future command need
# a tolerance, give it a row of its own with the bound stated here.
a=$1
b=$2
dir=$(mktemp -d /tmp/qcar-optlevels-XXXXXX)
trap 'rm -rf "$dir"' EXIT
printf '[vehicle]\nm1 = 5\nm2 = 2000\nkt = 1e9\n' > "$dir/extreme.ini"
failed=0
runs=0
while read -r args; do
	case $args in ''|'#'*) continue ;; esac
	args=$(printf '%s' "$args" | sed "s|{DIR}|$dir|g")
	runs=$((runs + 1))
	# shellcheck disable=SC2086
	"$a" $args >"$dir/a" 2>&1; sa=$?
	# shellcheck disable=SC2086
	"$b" $args >"$dir/b" 2>&1; sb=$?
	if [ "$sa" != "$sb" ] || ! cmp -s "$dir/a" "$dir/b"; then
		echo "FAIL -O0 and -O2 differ: qcar $args"
		diff "$dir/a" "$dir/b" | head -20
		failed=1
	fi
done <<'ROWS'
modes --format csv
modes
modes --format csv --c 0
modes --format csv --c 5000
modes --format csv --c 20000
modes --format csv --vehicle {DIR}/extreme.ini
modes --format csv --m1 1e-3 --m2 1e6 --k 1e-2 --kt 1e12 --c 1e-6
bode --format csv
bode --format csv --outputs body,wheel,body_acc,travel,tire --points 3000
bode --peaks --format csv
bode --format csv --c 0 --fmin 0.5 --fmax 20
pulse --format csv
pulse --format csv --input step --c 0 --duration 20
pulse --format csv --input sine --frequency 11 --extra travel,tire
fft --format csv
fft --format csv --window hann --pad 4
paper
paper --format csv --c 150
modes --model full --format csv
bode --model half --format csv
pulse --model half --format csv --dt 0.01
fft --model full --format csv
model --model full
road --model full --format csv --duration 60
road --model half --coherence identical --no-simulation --format csv
sweep --model half --set kf=15000,20000 --set cr=900:1500:3 --format csv --quiet
ROWS
[ "$failed" = 0 ] && echo "optlevels: $runs command lines identical at -O0 and -O2" ||
	echo "optlevels: differences found"
exit $failed
