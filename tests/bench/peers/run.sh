#!/bin/sh
# make bench-peers: the paper study (modes, Bode, pulse response, spectrum)
# in SciPy (paper.py) and in GNU Octave with the control package (paper.m),
# measured on this machine as whole processes against /bin/true and qcar
# paper, paired medians (bench_startup --rounds), then each script's own
# split between start-up (interpreter, imports, package) and compute.  A
# peer that is not installed is reported "not measured", never estimated.
# Then the road study against SciPy (road.py), and the sweep against a
# vectorised NumPy script computing the same columns (sweep.py).
#   run.sh BENCH_STARTUP QCAR [ROUNDS]
set -u
bench=$1 qcar=$2 rounds=${3:-11}
here=$(dirname "$0")

python=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do
	if "$p" -c 'import numpy, scipy' >/dev/null 2>&1; then python=$p; break; fi
done
octave=""
for o in ${OCTAVE:-} octave-cli octave; do
	if "$o" --norc --quiet --eval 'pkg load control' >/dev/null 2>&1; then octave=$o; break; fi
done

set -- /bin/true -- "$qcar" paper
[ -n "$python" ] && set -- "$@" -- "$python" "$here/paper.py"
[ -n "$octave" ] && set -- "$@" -- "$octave" --norc --quiet "$here/paper.m"
echo "the paper study, whole processes (x 2nd: against qcar paper):"
"$bench" --rounds "$rounds" -- "$@" || exit 1

echo
if [ -n "$python" ]; then
	echo "SciPy: $("$python" -c 'import sys, numpy, scipy; print("Python %d.%d, NumPy %s, SciPy %s" % (sys.version_info[0], sys.version_info[1], numpy.__version__, scipy.__version__))')"
	for i in 1 2 3 4 5; do "$python" "$here/paper.py"; done
else
	echo "SciPy: not measured (no python3 with numpy and scipy; Debian: apt-get install python3-scipy)"
fi
if [ -n "$octave" ]; then
	echo "Octave: $("$octave" --version | head -n 1), control $("$octave" --norc --quiet --eval 'p = pkg("list", "control"); disp(p{1}.version)' 2>/dev/null)"
	for i in 1 2 3 4 5; do "$octave" --norc --quiet "$here/paper.m" 2>/dev/null; done
else
	echo "Octave: not measured (no octave with the control package; Debian: apt-get install octave octave-control)"
fi

# The road study (qcar road: Lyapunov, quadrature, a 600 s simulation with
# Welch) against SciPy's Lyapunov solver, lsim and welch (road.py); a few
# rounds, as SciPy's simulation alone takes seconds.
echo
if [ -n "$python" ]; then
	echo "the road study, whole processes (x 2nd: against qcar road):"
	"$bench" --rounds 3 -- /bin/true -- "$qcar" road -- "$python" "$here/road.py" || exit 1
	"$python" "$here/road.py"
else
	echo "road study in SciPy: not measured (no python3 with numpy and scipy)"
fi

# The sweep: 10^6 random designs in the issue's ranges, the modes and every
# ride metric (Wk included), qcar on one thread writing its CSV, against
# the vectorised NumPy script computing the same columns (sweep.py, which
# first checks its columns against qcar's CSV of 20,000 designs), whole
# processes, the script without output and writing its CSV, then the
# script's own compute time.
echo
if [ -n "$python" ]; then
	tmp=$(mktemp -d "${TMPDIR:-/tmp}/qcar-peers-XXXXXX") || exit 1
	ranges="--m1 20:200 --m2 100:2000 --k 5e3:2e5 --c 0:2e4 --kt 5e4:1e6"
	"$qcar" sweep --random 20000 --seed 1 $ranges --format csv --quiet -o "$tmp/check.csv" &&
		"$python" "$here/sweep.py" --check "$tmp/check.csv" || { rm -rf "$tmp"; exit 1; }
	echo "the sweep, 10^6 designs, whole processes (x 2nd: against qcar sweep --threads 1):"
	"$bench" --rounds 5 -- /bin/true -- "$qcar" sweep --random 1000000 --seed 1 $ranges \
		--threads 1 --format csv --quiet -o "$tmp/sweep.csv" -- \
		"$python" "$here/sweep.py" 1000000 -- \
		"$python" "$here/sweep.py" 1000000 --csv "$tmp/peer.csv" || { rm -rf "$tmp"; exit 1; }
	rm -rf "$tmp"
	for i in 1 2 3; do "$python" "$here/sweep.py" 1000000 2000; done
else
	echo "sweep in NumPy: not measured (no python3 with numpy and scipy)"
fi

# The full car's frequency response (14 states, 4 contacts, 16 outputs,
# 1000 points): python-control's method (a dense solve per frequency) in
# NumPy and scipy.signal.freqresp per pair (ride.py, which also checks its
# |H| against qcar's CSV), and Octave's freqresp and bode (ride.m); qcar's
# own figures are bench_ride's (make bench).
echo
tmp=$(mktemp -d "${TMPDIR:-/tmp}/qcar-peers-XXXXXX") || exit 1
"$qcar" bode --model full --format csv -o "$tmp/full.csv" || { rm -rf "$tmp"; exit 1; }
if [ -n "$python" ]; then
	"$python" -W ignore "$here/ride.py" --check "$tmp/full.csv"
else
	echo "full car in NumPy: not measured (no python3 with numpy and scipy)"
fi
if [ -n "$octave" ]; then
	"$octave" --norc --quiet "$here/ride.m" 2>/dev/null
else
	echo "full car in Octave: not measured (no octave with the control package)"
fi
rm -rf "$tmp"
echo "the full car in qcar (bench_ride):"
"$(dirname "$bench")/bench_ride"

# A half car's sweep (ride_sweep.py): every road row exact with the rear
# wheel's delay, by SciPy's Lyapunov solver with expm per design in a loop
# and by a quadrature vectorised over the designs; qcar's own figures are
# bench_ride_sweep's, on designs drawn the same way.
echo
if [ -n "$python" ]; then
	"$python" -W ignore "$here/ride_sweep.py" 2000
else
	echo "half-car sweep in SciPy: not measured (no python3 with numpy and scipy)"
fi
echo "the half car's sweep in qcar (bench_ride_sweep):"
"$(dirname "$bench")/bench_ride_sweep"
