#!/bin/sh
# cli-mpi.sh: a dispersion spread over 2 MPI ranks (mpirun -np 2 apogee dispersion ...)
# writes the same samples.jsonl, summary.json, definition.json, page and figures, and
# prints the same table, as one process. Skipped (77) unless apogee was configured
# --with-mpi and mpirun is there; as root, mpirun needs --allow-run-as-root.
. "$top_srcdir/tests/lib.sh"

if [ "${AP_HAVE_MPI:-no}" != yes ] || [ -z "${MPIRUN:-}" ]; then
	echo "SKIP: apogee was built without MPI (./configure --with-mpi)"
	exit 77
fi
as_root=""
[ "$(id -u)" = 0 ] && as_root="--allow-run-as-root"
DEF="$FIX/dispersion-small.ini"
D="$SCRATCH"

run "$APOGEE" dispersion "$DEF" -o "$D/one" --quiet --threads 1
[ "$status" = 0 ] || fail "one process: exit $status: $(cat "$SCRATCH/err")"
cp "$SCRATCH/out" "$D/one.txt"
# shellcheck disable=SC2086
run "$MPIRUN" $as_root --oversubscribe -np 2 "$APOGEE" dispersion "$DEF" -o "$D/two" --quiet --threads 1
[ "$status" = 0 ] || fail "2 ranks: exit $status: $(cat "$SCRATCH/err")"
for f in samples.jsonl summary.json definition.json dispersion.html; do
	cmp -s "$D/one/$f" "$D/two/$f" || fail "2 ranks: $f differs from one process's"
done
for f in "$D"/one/figures/*.png; do
	cmp -s "$f" "$D/two/figures/$(basename "$f")" || fail "2 ranks: figures/$(basename "$f") differs"
done
cmp -s "$D/one.txt" "$SCRATCH/out" || fail "2 ranks: the table on stdout differs"
ls -A "$D/two" | grep -q '^\.rank' && fail "2 ranks: the rank folders were left behind"
# --shard under mpirun is misuse
# shellcheck disable=SC2086
run "$MPIRUN" $as_root --oversubscribe -np 2 "$APOGEE" dispersion "$DEF" -o "$D/three" --shard 1/2
[ "$status" != 0 ] || fail "--shard under mpirun was accepted"
grep -q "the ranks are the shards" "$SCRATCH/err" || fail "--shard under mpirun: $(cat "$SCRATCH/err")"
finish
