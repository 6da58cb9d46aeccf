#!/bin/sh
# Run every test binary given; report each, exit non-zero if any failed.
build=$1; shift
failed=0
for t in "$@"; do
	if "$t" --jobs=2 >"$t.log" 2>&1; then
		printf 'PASS %s: %s\n' "${t##*/}" "$(tail -n 1 "$t.log")"
	else
		printf 'FAIL %s\n' "${t##*/}"; tail -n 40 "$t.log"; failed=1
	fi
done
[ "$failed" = 0 ] && echo "all tests passed" || echo "some tests FAILED"
exit $failed
