#!/bin/sh
# cli-commands.sh: every command end to end: help, output formats, the paper's numbers
# through the CLI (paper values within the issue's tolerances), files written.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON output"; exit 99; }

# --- help and version
expect 0 "" "$APOGEE" --help
out_has "Usage: apogee COMMAND"
for c in motors fly sweep converge interactive report; do
	out_has "  $c "
done
for c in motors fly sweep converge interactive report; do
	expect 0 "" "$APOGEE" "$c" --help
	out_has "Usage: apogee $c"
done
expect 0 "" "$APOGEE" --version
out_has "apogee "

# --- motors: the maxima (MODEL.md)
expect 0 "" "$APOGEE" motors
out_has "Stage 1 (MR): 14.8073"
out_has "Stage 2 (MR): 11.5534"
out_has "Stage 3 (MR): 8.0905"
out_has "Orion 50S XL"
expect 0 "" "$APOGEE" motors --json
json_check "[round(s['mr_max'], 4) for s in j['stages']] == [14.8073, 11.5534, 8.0905]"
json_check "abs(j['stages'][0]['avg_thrust_n'] - 140802 * 4.44822) < 1e-6"

# --- fly: the paper's table (apogee 1,145 km, Mach 8.155 / 14.781, dv 2.044 / 1.209 / 0.028)
expect 0 "" "$APOGEE" fly
out_has "Maximum altitude:     1145."
out_has "Stage 3 delta-V: 0.028 km/s"
expect 0 "" "$APOGEE" fly --json
for k in stage_mr mr_overall payload_kg method dt_s apogee_m t_apogee_s t_karman_up_s t_karman_down_s \
	t_impact_s v_impact_mps mach_max_ascent mach_max_descent stage_dv_mps burnout steps; do
	json_check "'$k' in j"
done
json_check "abs(j['apogee_m'] / 1145e3 - 1) < 1e-3 and abs(j['t_apogee_s'] - 642) <= 1"
json_check "abs(j['mach_max_ascent'] / 8.155 - 1) < 1e-3 and abs(j['mach_max_descent'] / 14.781 - 1) < 1e-3"
json_check "abs(j['stage_dv_mps'][0] / 2044 - 1) < 1e-3 and abs(j['stage_dv_mps'][2] - 28) <= 2"
json_check "j['method'] == 'euler' and j['dt_s'] == 0.01 and j['payload_kg'] == 3000 and len(j['burnout']) == 3"
json_check "all(set(b) >= {'t_s', 'h_m', 'v_mps'} for b in j['burnout'])"

# a flight cut short: times that never happen are null
expect 0 "" "$APOGEE" fly --t-max 50 --json
json_check "j['t_impact_s'] is None and j['t_karman_down_s'] is None and j['burnout'][0]['t_s'] is None"
# ... and so is an apogee not reached: the highest altitude so far is reported apart (issue 7)
expect 0 "" "$APOGEE" fly --t-max 300 --json
json_check "j['apogee_m'] is None and j['t_apogee_s'] is None and j['h_max_m'] > 500e3 and j['t_h_max_s'] == 300"
json_check "j['mach_max_descent'] is None and j['q_max_descent_pa'] is None and j['accel_max_descent_g0'] is None"
json_check "j['mach_max_ascent'] > 8 and j['t_karman_down_s'] is None and j['t_impact_s'] is None"
expect 0 "" "$APOGEE" fly --t-max 300
out_has "Maximum altitude:     not reached"
out_has "Highest altitude:     "
out_has "Mach:                 8.155 (not reached)"
out_has "Maximum dynamic pressure, descent:  not reached"
# the design loads, in the unit that fits: about 100 kPa at 39 s on the ascent, MPa at impact
expect 0 "" "$APOGEE" fly
out_has "Maximum dynamic pressure, ascent:   100."
out_has " kPa at 39."
out_has " MPa at 1198."
out_has "Maximum acceleration, ascent:       5.90 g0 at 69.10 s"
# a maximum inside a long DOPRI5 step (drag-free fall): RK4 at dt = 0.05 s, independent, agrees
"$APOGEE" fly --method rk4 --dt 0.05 --no-drag --gravity uniform --payload 2000 --mr 12,11,8 --json \
	>"$SCRATCH/rk4-fall.json" || fail "rk4 fall"
expect 0 "" "$APOGEE" fly --method dopri5 --no-drag --gravity uniform --payload 2000 --mr 12,11,8 --json
json_check "abs(j['mach_max_descent'] - json.load(open('$SCRATCH/rk4-fall.json'))['mach_max_descent']) < 1e-5"
json_check "abs(j['mach_max_descent'] - 17.68) < 0.01 and abs(j['t_mach_max_descent_s'] - j['t_karman_down_s']) < 1e-6"

# model switches change the flight
expect 0 "" "$APOGEE" fly --no-drag --json
json_check "j['apogee_m'] > 1146e3 and j['drag'] is False"
expect 0 "" "$APOGEE" fly --gravity uniform --payload 2000 --mr 14,11,8 --dt 0.02 --json
json_check "j['payload_kg'] == 2000 and j['stage_mr'] == [14, 11, 8] and j['gravity'] == 'uniform' and j['dt_s'] == 0.02"

# the integrators and atmospheres (issue: exact integration)
# dopri5 at its defaults against RK4 at dt = 0.002 s, an independent integrator: within 1 m
"$APOGEE" fly --method rk4 --dt 0.002 --json >"$SCRATCH/rk4.json" || fail "rk4 flight"
expect 0 "" "$APOGEE" fly --method dopri5 --json
json_check "j['method'] == 'dopri5' and j['dt_s'] is None and j['rtol'] == 1e-9 and j['atol'] == 1e-6"
json_check "j['rhs_evals'] <= 3000 and abs(j['apogee_m'] - json.load(open('$SCRATCH/rk4.json'))['apogee_m']) < 1"
for k in q_max_ascent_pa t_q_max_ascent_s h_q_max_ascent_m q_max_descent_pa t_q_max_descent_s h_q_max_descent_m \
	accel_max_ascent_g0 t_accel_max_ascent_s h_accel_max_ascent_m accel_max_descent_g0 t_accel_max_descent_s \
	h_accel_max_descent_m h_max_m rhs_evals dv_budget; do json_check "'$k' in j"; done
# the old keys did not say which part of the flight they came from (issue 7)
for k in q_max_pa t_q_max_s h_q_max_m accel_max_g0 t_accel_max_s; do json_check "'$k' not in j"; done
json_check "all(abs(b['ideal_mps'] - b['gravity_loss_mps'] - b['drag_loss_mps'] - b['achieved_mps']) < 1e-3 for b in j['dv_budget'])"
expect 0 "" "$APOGEE" fly --method rk4 --dt 0.05 --json
json_check "j['method'] == 'rk4' and abs(j['burnout'][0]['t_s'] - 69.1) < 1e-9"
# US 1976 is not the paper's table: the apogee moves (by kilometres)
expect 0 "" "$APOGEE" fly --atmosphere us1976 --method dopri5 --json
json_check "abs(j['apogee_m'] - json.load(open('$SCRATCH/rk4.json'))['apogee_m']) > 1000"
expect 0 "" "$APOGEE" fly --density-interp log --json
expect 0 "" "$APOGEE" sweep --mr3 half:max:2 --method dopri5 --atmosphere us1976 --json --quiet
json_check "j['best']['method'] == 'dopri5' and len(j['flights']) == 4"
expect 0 "" "$APOGEE" converge --method dopri5 --rtol 1e-6,1e-9 --json
json_check "[p['rtol'] for p in j['points']] == [1e-6, 1e-9] and j['points'][1]['rhs_evals'] > j['points'][0]['rhs_evals']"

# the trace
expect 0 "" "$APOGEE" fly --csv "$SCRATCH/trace.csv" --sample 1
head -n 1 "$SCRATCH/trace.csv" | grep -qF "time (s),altitude (m),velocity (m/s),acceleration (g0),mach (1),mass (kg),stage (1)" ||
	fail "trace header: $(head -n 1 "$SCRATCH/trace.csv")"
rows=$(($(wc -l <"$SCRATCH/trace.csv") - 1))
[ "$rows" -ge 1195 ] && [ "$rows" -le 1205 ] || fail "trace has $rows rows at 1 s for a ~1200 s flight"
ls "$SCRATCH" | grep -q '\.tmp-' && fail "a temporary file was left behind"

# vehicles by name and by path; a copied data folder
expect 0 "" "$APOGEE" fly --vehicle pegasus-xl --json
expect 0 "" "$APOGEE" fly --vehicle "$FIX/single-stage.ini" --data-dir "$top_srcdir/data" --json
json_check "len(j['stage_mr']) == 1 and j['stage_mr'][0] == 5"

# --- sweep
expect 0 "" "$APOGEE" sweep --mr3 half:max:1 --json --quiet
json_check "len(j['flights']) == 6 and set(j['flights'][0]) >= {'stage_mr', 'mr_overall', 'apogee_m', 't_apogee_s'}"
json_check "j['apogee_max_m'] == j['best']['apogee_m'] and j['apogee_min_m'] < j['apogee_max_m']"
json_check "abs(j['apogee_min_m'] / 1089e3 - 1) < 2e-3"
[ -s "$SCRATCH/err" ] && fail "--quiet sweep wrote to stderr: $(cat "$SCRATCH/err")"
expect 0 "Number of flights: 6" "$APOGEE" sweep --mr3 half:max:1 --csv "$SCRATCH/sweep.csv"
grep -q "Estimated run time" "$SCRATCH/err" || fail "no estimate before the sweep"
grep -q "Execution time" "$SCRATCH/err" || fail "no wall time after the sweep"
grep -q '\[#' "$SCRATCH/err" && fail "a progress bar on a non-terminal stderr"
out_has "Best Flight Data:"
out_has "Trajectory Range:"
[ "$(wc -l <"$SCRATCH/sweep.csv")" -eq 7 ] || fail "sweep CSV should have a header and 6 rows"

# --- converge
expect 0 "" "$APOGEE" converge --dt 0.1,0.01 --json
json_check "[p['dt_s'] for p in j['points']] == [0.1, 0.01] and all('apogee_m' in p and 't_apogee_s' in p for p in j['points'])"
expect 0 "" "$APOGEE" converge --dt 1,0.5
out_has "apogee time"

# --- interactive, answered through a pipe
printf '14 max\n11.5534\n8.0905\n0.5\n0.01\n\ny\ny\n' >"$SCRATCH/answers"
"$APOGEE" interactive <"$SCRATCH/answers" >"$SCRATCH/out" 2>"$SCRATCH/err"
status=$?
[ "$status" -eq 0 ] || fail "interactive exited $status: $(cat "$SCRATCH/err")"
out_has "Stage 1 (MR): 14.8073"
out_has "Number of simulations: 3"
out_has "Best Flight Data:"
printf 'n\n' | "$APOGEE" interactive >/dev/null 2>&1
[ $? -eq 2 ] || fail "interactive with a bad answer on a pipe should exit 2"
# an answer longer than the reader's line (254 characters) is refused, not split into two
# answers ("max", 252 blanks and "7" had answered stage 1 with max and stage 2 with 7)
{ printf 'max'; printf '%252s' ''; printf '7\nmax\n0.01\n\nn\nn\n'; } >"$SCRATCH/long-answer"
"$APOGEE" interactive <"$SCRATCH/long-answer" >"$SCRATCH/out" 2>"$SCRATCH/err"
[ $? -eq 2 ] || fail "interactive took an over-long answer"
grep -qF "is longer than 254 characters" "$SCRATCH/err" || fail "interactive's long answer: $(cat "$SCRATCH/err")"

finish
