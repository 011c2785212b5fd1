#!/bin/sh
# bench_disp.sh: `make bench`'s dispersion figures (issue 12): samples per second of
# bench/dispersion.ini (10^4 samples, 10 inputs, dopri5) on 1 and 2 threads and, when
# apogee was built --with-mpi, on 2 MPI ranks of one thread each; the peak RSS at 10^4,
# 10^5 and 10^6 samples, and whether it is flat; the P5 apogee with its interval. A
# benchmark: it prints, it never fails on speed.
set -u
: "${top_srcdir:=.}" "${top_builddir:=.}"
A="$top_builddir/src/apogee"
DEF="$top_srcdir/bench/dispersion.ini"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

rate() { sed -n 's/.* samples\/s$//; s/.*: \([0-9.]*\) samples\/s/\1/p' "$1"; }
echo "dispersion ($DEF: 10^4 samples, 10 inputs, dopri5 defaults):"
for th in 1 2; do
	"$A" dispersion "$DEF" -o "$T/t$th" --threads "$th" >"$T/t$th.out" 2>"$T/t$th.err"
	echo "  $th thread(s): $(grep -o '[0-9.]* samples/s' "$T/t$th.err")"
done
cmp -s "$T/t1/summary.json" "$T/t2/summary.json" && echo "  summary.json the same on 1 and 2 threads"
if [ -n "${MPIRUN:-}" ] && ldd "$A" 2>/dev/null | grep -q libmpi; then
	root=""
	[ "$(id -u)" = 0 ] && root="--allow-run-as-root"
	s=$(date +%s.%N)
	# shellcheck disable=SC2086
	"$MPIRUN" $root --oversubscribe -np 2 "$A" dispersion "$DEF" -o "$T/mpi" --threads 1 >/dev/null 2>&1
	e=$(date +%s.%N)
	echo "  2 MPI ranks x 1 thread: $(echo "10000 / ($e - $s)" | bc -l | xargs printf '%.0f') samples/s wall (mpirun's start included)"
	cmp -s "$T/t1/summary.json" "$T/mpi/summary.json" && echo "  summary.json the same on 2 ranks"
else
	echo "  2 MPI ranks: not built (./configure --with-mpi)"
fi
# Peak RSS against the sample count: up to 65,536 samples the summary holds them in
# memory; beyond, they spill to temporary files in the output folder and the summary
# reads them back in passes, so 10^6 samples (about a minute on 2 threads, a few hundred
# MB of samples.jsonl, deleted at once) take the memory of 10^5.
for n in 10000 100000 1000000; do
	sed "s/^samples = .*/samples = $n/" "$DEF" >"$T/d$n.ini"
	/usr/bin/time -f '%M' -o "$T/rss$n" "$A" dispersion "$T/d$n.ini" -o "$T/r$n" --threads 2 >/dev/null 2>"$T/r$n.err"
	echo "  $n samples: peak RSS $(awk '{printf "%.1f MB", $1 / 1024}' "$T/rss$n") ($(grep -o '[0-9.]* samples/s' "$T/r$n.err"))"
	rm -rf "$T/r$n"
done
awk -v a="$(cat "$T/rss10000")" -v b="$(cat "$T/rss1000000")" 'BEGIN {
	flat = b <= 1.2 * a + 4096
	printf "  RSS %s in the sample count: 10^6 samples take %.2f x the RSS of 10^4 (flat: at most 1.2 x + 4 MB)\n",
	       flat ? "flat" : "NOT flat", b / a }'
python3 - "$T/t1/summary.json" <<'PY' 2>/dev/null || true
import json, sys
j = json.load(open(sys.argv[1]))["outputs"]["apogee_m"]
p = j["percentiles"]["p5"]
print("  P5 apogee %.3f km, 95 %% bootstrap interval %.3f-%.3f km, Wilks 95 %% lower bound %.3f km; mean %.3f km, "
      "sd %.3f km" % (p["value"] / 1e3, p["ci95_lo"] / 1e3, p["ci95_hi"] / 1e3, j["wilks95"]["p5_lower"] / 1e3,
                      j["mean"] / 1e3, j["sd"] / 1e3))
PY
