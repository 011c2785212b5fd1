#!/bin/sh
# cli-limits.sh: bounded work and memory (issue 8): sweep counts that used to wrap, flights
# that ran without end, traces that grew without bound, the thread cap, and the streamed
# sweep's outputs. Every command here used to crash, run for minutes or exit 0 wrongly.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON output"; exit 99; }

# timed CMD...: 'expect' under a 30 s watchdog, so a regression fails instead of hanging
T="timeout -k 5 30"

# --- sweep counts: some 2.5 million points a stage, 1.5e19 flights, wrapped past 2^64 to a
# few flights (2^64 + 26 flew 26 and exited 0); 10^21 showed as 3.9e18
expect 2 "more than the 1e+12 a sweep may fly" $T "$APOGEE" sweep --yes --quiet \
	--mr1 1.0001:14.8:0.0000056 --mr2 1.0001:11.5:0.0000043 --mr3 1.0001:8.09:0.0000026
[ -s "$SCRATCH/out" ] && fail "a refused sweep printed: $(head -c 200 "$SCRATCH/out")"
expect 2 "the grid has 1e+21 flights, more than the 1e+12" $T "$APOGEE" sweep --yes \
	--mr1 1.0001:14.8:0.00000138 --mr2 1.0001:11.5:0.00000105 --mr3 1.0001:8.09:0.000000709

# a report definition's [grid] obeys the same limit (it never asked before)
cat >"$SCRATCH/huge.ini" <<INI
[report]
name = huge
vehicle = pegasus-xl
[grid]
mr1 = 1.0001:14.8:0.0000056
mr2 = 1.0001:11.5:0.0000043
mr3 = 1.0001:8.09:0.0000026
INI
expect 2 "[grid]: the grid has" $T "$APOGEE" report "$SCRATCH/huge.ini" -o "$SCRATCH/huge-out" --quiet
[ -e "$SCRATCH/huge-out" ] && fail "a refused report wrote its folder"
# ... and its confirmation rule: a grid of hours needs --yes without a terminal
cat >"$SCRATCH/long.ini" <<INI
[report]
name = long
vehicle = pegasus-xl
[grid]
mr1 = half:max:0.01
mr2 = half:max:0.01
INI
expect 2 "add --yes to run it without a terminal" $T "$APOGEE" report "$SCRATCH/long.ini" -o "$SCRATCH/long-out" --threads 1
[ -e "$SCRATCH/long-out" ] && fail "an unconfirmed report wrote its folder"

# --- single flights: each one used to run for minutes or forever
expect 2 "more than its budget of 100000000 (--max-steps)" $T "$APOGEE" fly --dt 1e-300
expect 2 "would take about 1.2e+10 steps" $T "$APOGEE" fly --dt 1e-7
expect 2 "(--max-steps)" $T "$APOGEE" converge --dt 1e-300
expect 2 "--rtol: 1e-300 is below 1e-14" $T "$APOGEE" fly --method dopri5 --rtol 1e-300
expect 2 "--rtol: 1e-300 is below 1e-14" $T "$APOGEE" converge --method dopri5 --rtol 1e-4,1e-300
expect 2 "longer than the flight may last" $T "$APOGEE" fly --dt 1e300
expect 2 "longer than the flight may last" $T "$APOGEE" sweep --dt 1e300 --mr1 half:max:4
expect 2 "longer than the whole flight" $T "$APOGEE" fly --dt 1e5
# a motor that burns for 1e300 s: no impact before the 10^6 s cap
sed 's/^burn_time_s = 10$/burn_time_s = 1e300/' "$FIX/single-stage.ini" >"$SCRATCH/long-burn.ini"
expect 2 "(--max-steps)" $T "$APOGEE" fly --vehicle "$SCRATCH/long-burn.ini"
# the budget by name: the paper's flight takes 119,828 steps
expect 2 "more than its budget of 100000 (--max-steps)" $T "$APOGEE" fly --max-steps 100000
# a budget one step above the need changes nothing: the same flight as without one
expect 0 "" $T "$APOGEE" fly --json
free=$(python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['apogee_m']))" "$SCRATCH/out")
expect 0 "" $T "$APOGEE" fly --max-steps 119829 --json
json_check "j['steps'] == 119828 and j['apogee_m'] == $free and abs(j['apogee_m'] / 1145e3 - 1) < 1e-3"
expect 2 "--max-steps: '0' is not a whole number" $T "$APOGEE" fly --max-steps 0
expect 2 "--max-steps: '1.5' is not a whole number" $T "$APOGEE" sweep --max-steps 1.5
# a flight estimated over three minutes asks first (here: no terminal, so --yes is needed)
# (dt 5e-8 s: 2.4e10 steps, six minutes at 15 ns a step)
expect 2 "this flight is estimated to take" $T "$APOGEE" fly --dt 5e-8 --max-steps 1000000000000
expect 2 "this convergence study is estimated to take" $T "$APOGEE" converge --dt 0.01,5e-8 \
	--max-steps 1000000000000

# --- traces: --sample 1e-300 grew to 889 MB in 8 s
expect 2 "--sample: 1e-300 s is below the shortest interval, 0.0001 s" $T "$APOGEE" fly --sample 1e-300 --csv "$SCRATCH/t.csv"
expect 2 "--sample: 0 s must be positive" $T "$APOGEE" fly --sample 0 --csv "$SCRATCH/t.csv"
expect 1 "more than 4000000 samples" $T "$APOGEE" fly --sample 0.0001 --csv "$SCRATCH/t.csv"
[ -e "$SCRATCH/t.csv" ] && fail "a refused trace was written"
sed 's/^trace_interval_s = 1$/trace_interval_s = 1e-300/' "$FIX/small-report.ini" >"$SCRATCH/trace.ini"
cp "$FIX/script-vehicle.ini" "$SCRATCH/"
expect 2 "trace_interval_s: 1e-300 s is below the shortest trace interval" $T "$APOGEE" report "$SCRATCH/trace.ini" \
	-o "$SCRATCH/trace-out"

# --- threads: up to 1024 (more than flights is fine), not 16
expect 0 "" $T "$APOGEE" sweep --threads 64 --quiet --mr1 half:max:4 --json
json_check "len(j['flights']) == 3"
expect 0 "" $T "$APOGEE" sweep --threads 1024 --quiet --mr1 half:max:4 --dt 0.1
expect 2 "--threads: '1025' is not a whole number from 1 to 1024" $T "$APOGEE" sweep --threads 1025

# --- the streamed sweep: the same flights, in grid order, in the CSV and the JSON
expect 0 "" $T "$APOGEE" sweep --threads 3 --quiet --mr1 half:max:2 --mr2 half:max:2 --dt 0.1 --json \
	--csv "$SCRATCH/s.csv"
python3 - "$SCRATCH/out" "$SCRATCH/s.csv" <<'PY' || fail "the streamed sweep's CSV and JSON disagree"
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.reader(open(sys.argv[2])))[1:]
f = j['flights']
assert len(f) == len(rows) == 5 * 4, (len(f), len(rows))   # 7.40, 9.40, 11.40, 13.40, 14.81 x 4
prev = None
for a, r in zip(f, rows):
    assert abs(a['apogee_m'] - float(r[4])) <= 1e-9 * a['apogee_m'], (a, r)
    key = tuple(a['stage_mr'])
    assert prev is None or key > prev, (prev, key)   # grid order: stage 1 slowest
    prev = key
assert j['apogee_max_m'] == max(x['apogee_m'] for x in f)
assert j['apogee_min_m'] == min(x['apogee_m'] for x in f)
assert j['best']['apogee_m'] == j['apogee_max_m']
PY

finish
