#!/bin/sh
# cli-validity.sh: issue 13's numbers a reviewer can trust, end to end: `fly --error` and
# the report's numerical_error (an error bar checked against an independent converged
# flight, DOPRI5 at rtol 1e-12), and the model-validity ledger (`fly --json` validity,
# the report's summary.json and its "Model validity" table), against the tables' own
# limits: the v2 Cd table ends at Mach 5.496710526, the paper's atmosphere at 1000 km.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON output"; exit 99; }

run "$APOGEE" fly --help
out_has "--error"
run "$APOGEE" fly --json --method dopri5 --rtol 1e-12 --atol 1e-9
cp "$SCRATCH/out" "$SCRATCH/conv.json"
run "$APOGEE" fly --json --error
[ "$status" -eq 0 ] || fail "fly --json --error exited $status: $(cat "$SCRATCH/err")"
cp "$SCRATCH/out" "$SCRATCH/fly.json"
# the paper's numbers did not move
json_check "j['apogee_m'] == 1145137.7725705598 and j['steps'] == 119828"
# the error bar (value minus the better value) within 1 % of the true error
json_check "abs(j['numerical_error']['apogee_m'] - (j['apogee_m'] - json.load(open('$SCRATCH/conv.json'))['apogee_m'])) < 0.01 * 183"
json_check "j['numerical_error']['rerun'] == 'dt 0.005 s' and j['numerical_error']['method'] == 'euler'"
json_check "len(j['numerical_error']['stage_dv_mps']) == 3 and j['numerical_error']['step_rounding']['t_apogee_s'] > 0"
# the ledger: one altitude span around the apogee, from 1000 km up; Mach spans beyond 5.4967
json_check "[s['kind'] for s in j['validity']].count('altitude_above_atmosphere') == 1"
json_check "all(s['t_start_s'] < j['t_apogee_s'] < s['t_end_s'] and abs(s['h_min_m'] - 1e6) < 1e-3 and s['h_max_m'] == j['apogee_m'] for s in j['validity'] if s['kind'] == 'altitude_above_atmosphere')"
json_check "all(s['kind'] in ('mach_above_cd_table', 'altitude_above_atmosphere') and s['text'] for s in j['validity'])"
json_check "any(s['kind'] == 'mach_above_cd_table' and s['t_start_s'] < j['t_mach_max_descent_s'] <= s['t_end_s'] for s in j['validity'])"
# inside every table: drag off (the Cd table unused) and a low apogee (t_max before 1000 km)
run "$APOGEE" fly --json --no-drag --t-max 100
json_check "j['validity'] == []"
# the text summary says so too
run "$APOGEE" fly
out_has "Model validity: Altitude up to 1145.1 km, above the atmosphere table's top, 1000.0 km"

# the report: summary.json's numerical_error and validity, the page's table and error bars
run "$APOGEE" report -o "$SCRATCH/r" --quiet
[ "$status" -eq 0 ] || fail "report exited $status: $(cat "$SCRATCH/err")"
cp "$SCRATCH/r/data/summary.json" "$SCRATCH/out"
json_check "abs(j['numerical_error']['apogee_m'] - json.load(open('$SCRATCH/fly.json'))['numerical_error']['apogee_m']) == 0"
json_check "j['validity'] == json.load(open('$SCRATCH/fly.json'))['validity']"
grep -qF '<h3 id="validity">Model validity</h3>' "$SCRATCH/r/index.html" || fail "the page has no Model validity table"
grep -qF '1145.138 km</strong> (numerical error -0.18 km, Euler dt 0.01 s)' "$SCRATCH/r/index.html" ||
	fail "the lede's apogee has no error bar"
grep -qF 'numerical error -0.06 s ±0.015 s (a step time), Euler dt 0.01 s' "$SCRATCH/r/index.html" ||
	fail "the apogee time has no error bar"
if command -v pdftotext >/dev/null; then
	pdftotext "$SCRATCH/r/report.pdf" "$SCRATCH/report.txt" || fail "pdftotext"
	grep -qF "Model validity" "$SCRATCH/report.txt" || fail "report.pdf has no Model validity section"
	grep -qF "numerical error -0.18 km" "$SCRATCH/report.txt" || fail "report.pdf has no apogee error bar"
fi

finish
