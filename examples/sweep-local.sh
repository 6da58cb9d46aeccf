#!/bin/sh
# A sweep in shards on one machine, merged into the file a single run
# writes: the same commands a Slurm job array runs, one per task.
#   usage: sh examples/sweep-local.sh [QCAR] [SHARDS]
set -eu
qcar=${1:-build/qcar}
shards=${2:-4}
dir=$(mktemp -d "${TMPDIR:-/tmp}/qcar-sweep-XXXXXX")
trap 'rm -rf "$dir"' EXIT
space='--random 20000 --seed 3 --k 1e4:5e4:log --c 500:4000 --m2 250:400'
i=0
while [ "$i" -lt "$shards" ]; do
	# one thread each: the shards themselves fill the cores
	"$qcar" sweep $space --format csv --quiet --threads 1 --shard "$i/$shards" \
		-o "$dir/part-$i.csv" &
	i=$((i + 1))
done
wait
"$qcar" merge "$dir"/part-*.csv -o "$dir/all.csv"
"$qcar" sweep $space --format csv --quiet -o "$dir/single.csv"
cmp "$dir/all.csv" "$dir/single.csv"
echo "$shards shards merged: $(($(wc -l <"$dir/all.csv") - 1)) designs, identical to one run"
