#!/bin/sh
# valgrind (memcheck) on the program's main command lines: every run must
# be free of memory errors and definite leaks, and exit as it does without
# valgrind.  Usage: tests/valgrind.sh QCAR 'VALGRIND COMMAND'
# Rows: EXPECTED-STATUS ARGUMENTS...; a command is covered by adding rows.
qcar=$1
vg=$2
dir=$(mktemp -d /tmp/qcar-valgrind-XXXXXX)
trap 'rm -rf "$dir"' EXIT
printf '[vehicle]\nm1 = 40\nc = 0\n' > "$dir/car.ini"
printf '[vehicle]\nm1 = 40\nm1 = 41\n' > "$dir/bad.ini"
failed=0
runs=0
while read -r want args; do
	case $want in ''|'#'*) continue ;; esac
	args=$(printf '%s' "$args" | sed "s|{DIR}|$dir|g")
	runs=$((runs + 1))
	# shellcheck disable=SC2086
	$vg --log-file="$dir/vg.log" "$qcar" $args >"$dir/out" 2>"$dir/err"
	got=$?
	if [ "$got" != "$want" ] || [ -s "$dir/vg.log" ]; then
		echo "FAIL valgrind: qcar $args (status $got, expected $want)"
		cat "$dir/vg.log" "$dir/err"
		failed=1
	fi
done <<'ROWS'
0 --help
0 --version
0 modes
0 modes --format csv
0 modes --format csv -o {DIR}/modes.csv
0 modes --vehicle {DIR}/car.ini --k 30000
0 modes --help
2 modes --m1 -1
2 modes --bogus
2 modes --vehicle {DIR}/bad.ini
2 modes --vehicle {DIR}/missing.ini
1 modes -o /dev/full
1 modes --m1 1e-310
2 bogus
0 bode --points 200
0 bode --format csv --points 200 --outputs body,travel -o {DIR}/bode.csv
0 bode --peaks --points 200
0 bode --freq 1,2,3 -o {DIR}/freq.txt
2 bode --fmin 10 --fmax 1
1 bode --c 0 --freq 1.2539235276611322
0 pulse --duration 2 --dt 0.01
0 pulse --format csv --input bump --width 0.3 -o {DIR}/pulse.csv
2 pulse --dt 0
0 fft --duration 2 --dt 0.01 --start 0.5 --width 0.5
0 fft --format csv --window hann --pad 2 -o {DIR}/fft.csv
2 fft --amplitude 0
0 paper
0 paper --format csv -o {DIR}/claims.csv
1 paper --outdir /dev/null
ROWS
[ "$failed" = 0 ] && echo "valgrind: $runs runs clean" || echo "valgrind: errors found"
exit $failed
