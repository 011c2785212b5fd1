#!/bin/sh
# cli-verify.sh: `apogee verify` end to end: help, the table and its verdict, the JSON
# keys, each group alone, the closed form against one computed here from the motor
# catalog (shared/spec/MODEL.md's figures, in Python), a reported number made wrong in a
# copy of the data folder failing with exit 3, JUnit XML that parses with one testcase
# per check, and the report's verification section showing the same checks.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON and XML output"; exit 99; }

expect 0 "" "$APOGEE" --help
out_has "  verify "
expect 0 "" "$APOGEE" verify --help
out_has "Usage: apogee verify"
out_has "--junit FILE"

# --- the table: every group, a PASS per check, the verdict line
expect 0 "" "$APOGEE" verify
for id in vacuum-coast-apogee vis-viva-apogee euler-order rk4-order dopri5-order paper-apogee \
	us1976-density-11km us1976-temperature-0km; do
	grep -q "^$id  *.* PASS " "$SCRATCH/out" || fail "the table has no passing row '$id'"
done
out_has "-- closed form"
out_has "-- order of convergence"
out_has "-- reference"
out_has "-- atmosphere"
grep -q "^verify: [0-9]* checks, [0-9]* passed, 0 failed: PASS$" "$SCRATCH/out" || fail "no PASS verdict: $(tail -1 "$SCRATCH/out")"
rows=$(grep -c " PASS " "$SCRATCH/out")

# --- JSON: the keys, the counts, and the closed form computed here
expect 0 "" "$APOGEE" verify --json
json_check "set(j) == {'checks', 'total', 'passed', 'failed', 'pass'}"
json_check "all(set(c) == {'id', 'group', 'what', 'source', 'expected', 'achieved', 'unit', 'error', 'tolerance', 'relative', 'pass'} for c in j['checks'])"
json_check "j['total'] == len(j['checks']) == $rows and j['failed'] == 0 and j['pass'] is True"
json_check "len(set(c['id'] for c in j['checks'])) == j['total']"
json_check "set(c['group'] for c in j['checks']) == {'closed-form', 'order', 'reference', 'atmosphere'}"
cp "$SCRATCH/out" "$SCRATCH/verify.json"
python3 - "$SCRATCH/verify.json" <<'PY' || fail "the closed form computed here disagrees"
# The default vehicle (the paper's, MR at the motors' maxima) without drag in uniform
# gravity: the catalog's figures, the paper's conversions, stage by stage.
import json, sys
from math import log
j = {c['id']: c for c in json.load(open(sys.argv[1]))['checks']}
lbm, lbf, g = 0.453592, 4.44822, 9.820
stages = [(69.1, 140802, 35656, 33121, 2408), (69.7, 36096, 9520, 8650, 824), (67.7, 7246, 1966, 1699, 243)]
m0 = [L / B / (L / B - 1) * P * lbm for tb, T, L, P, B in stages]
above, h, v, t = 3000 + sum(m0), 0.0, 0.0, 0.0
for i, (tb, T, L, P, B) in enumerate(stages):
    mp = P * lbm
    ve, R = T * lbf / (mp / tb), above / (above - mp)
    h += v * tb + ve * tb * (1 - log(R) / (R - 1)) - g * tb * tb / 2
    v += ve * log(R) - g * tb
    above -= m0[i]
    t += tb
want = {'burnout-speed': v, 'burnout-altitude': h, 'vacuum-coast-apogee': h + v * v / (2 * g),
        'vacuum-coast-apogee-time': t + v / g}
for k, w in want.items():
    for side in ('expected', 'achieved'):
        if abs(j[k][side] - w) > 1e-7 * abs(w):
            sys.exit('%s %s %r, computed here %r' % (k, side, j[k][side], w))
# the paper's apogee as printed, and the orders theory gives
assert j['paper-apogee']['expected'] == 1145 and j['paper-apogee']['unit'] == 'km'
assert abs(j['paper-apogee']['achieved'] - 1145.1377725705598) < 1e-9
assert j['euler-order']['expected'] == 1 and j['rk4-order']['expected'] == 4
assert 0.9 < j['euler-order']['achieved'] < 1.1 and 3.7 < j['rk4-order']['achieved'] < 4.3
# the 1976 standard's density at the 11 km' tropopause, as its tables print it
assert j['us1976-density-11km']['expected'] == 0.36392
assert abs(j['us1976-density-11km']['achieved'] / 0.36392 - 1) < 5e-5
PY

# --- one group; --list
expect 0 "" "$APOGEE" verify --group order --json
json_check "[c['id'] for c in j['checks']] == ['euler-order', 'rk4-order', 'dopri5-order']"
expect 0 "" "$APOGEE" verify --list
out_has "vis-viva-apogee"
grep -q "PASS" "$SCRATCH/out" && fail "--list shows results"
expect 2 "unknown group 'orders'" "$APOGEE" verify --group orders
expect 2 "unexpected argument" "$APOGEE" verify extra
expect 2 "" "$APOGEE" verify --bogus

# --- JUnit XML: parses, one testcase per check, classnames by group
expect 0 "" "$APOGEE" verify --junit "$SCRATCH/verify.xml"
if command -v xmllint >/dev/null; then
	xmllint --noout "$SCRATCH/verify.xml" || fail "xmllint rejects verify.xml"
fi
python3 - "$SCRATCH/verify.xml" "$rows" <<'PY' || fail "verify.xml is not the suite"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == 'testsuites', root.tag
suites = root.findall('testsuite')
assert [s.get('name') for s in suites] == ['verification'], suites
cases = suites[0].findall('testcase')
assert len(cases) == int(sys.argv[2]) == int(suites[0].get('tests')), len(cases)
assert {c.get('classname') for c in cases} == {'apogee.verify.' + g for g in ('closed-form', 'order', 'reference', 'atmosphere')}
assert not list(root.iter('failure'))
assert any(c.get('name') == 'paper-apogee' and c.get('classname') == 'apogee.verify.reference' for c in cases)
PY

# --- a reported number made wrong: that check fails, exit 3, and the JUnit says why
cp -R "$top_srcdir/data" "$SCRATCH/data"
chmod -R u+w "$SCRATCH/data"
sed 's/^paper = 1145$/paper = 1001/' "$top_srcdir/data/reference/paper.ini" >"$SCRATCH/data/reference/paper.ini"
expect 3 "" "$APOGEE" verify --data-dir "$SCRATCH/data" --junit "$SCRATCH/bad.xml"
grep -q "^paper-apogee  *.* FAIL " "$SCRATCH/out" || fail "paper-apogee does not fail against 1001 km"
grep -q "^verify: .*, 1 failed (paper-apogee): FAIL$" "$SCRATCH/out" || fail "verdict: $(tail -1 "$SCRATCH/out")"
python3 - "$SCRATCH/bad.xml" <<'PY' || fail "bad.xml lacks the failure"
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
f = [(c.get('name'), c.find('failure')) for c in root.iter('testcase') if c.find('failure') is not None]
assert len(f) == 1 and f[0][0] == 'paper-apogee', f
assert 'expected 1001 km, achieved 1145.13' in f[0][1].get('message'), f[0][1].get('message')
assert root.get('failures') == '1'
PY
expect 3 "" "$APOGEE" verify --data-dir "$SCRATCH/data" --json
json_check "j['failed'] == 1 and j['pass'] is False and [c['id'] for c in j['checks'] if not c['pass']] == ['paper-apogee']"
# an output that cannot be written is a failure, and nothing is left behind
expect 1 "" "$APOGEE" verify --junit "$SCRATCH/no/such/dir/v.xml"

# --- the report's verification section: the same checks
cat >"$SCRATCH/def.ini" <<'INI'
[report]
name = verify-test
vehicle = pegasus-xl
reference = paper
[verification]
rtol = 1e-10
INI
expect 0 "" "$APOGEE" report "$SCRATCH/def.ini" -o "$SCRATCH/report" --quiet
for id in vacuum-coast-apogee euler-order paper-apogee us1976-density-11km; do
	grep -q "<td class=\"name\">$id</td>" "$SCRATCH/report/index.html" || fail "the report's checks lack '$id'"
done
n=$(grep -c "<td>PASS</td>" "$SCRATCH/report/index.html")
[ "$n" -eq "$rows" ] || fail "the report shows $n passing checks, apogee verify $rows"
grep -q "$rows checks, $rows passed, 0 failed" "$SCRATCH/report/index.html" || fail "the report's checks text lacks the count"

finish
