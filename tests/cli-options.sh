#!/bin/sh
# cli-options.sh: the options every command shares mean the same everywhere ('half' and
# 'max' mass fractions, report overrides), unit suffixes in any case, motor names and
# specific impulse, the help texts, the report's closing line, and a quiet autoconf.
# Expected numbers come from the catalog files (data/motors/*.ini) and hand calculations.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON output"; exit 99; }

# The catalog's own figures, read here from the data files (MODEL.md's conversions).
catalog() {
	python3 - "$top_srcdir/data/motors" "$@" <<'PY'
import configparser, os, sys
d = sys.argv[1]
out = []
for stem in sys.argv[2:]:
    c = configparser.ConfigParser(inline_comment_prefixes=(';',))
    c.read(os.path.join(d, stem + ".ini"))
    m = c["motor"]
    # MR_max = loaded / burnout; Isp = total impulse / propellant, in lbf s / lbm = s
    out.append("%r %r" % (float(m["loaded_lbm"]) / float(m["burnout_lbm"]),
                          float(m["total_impulse_lbf_s"]) * 4.44822 / (float(m["propellant_lbm"]) * 0.453592 * 9.80665)))
print(" ".join(out))
PY
}
set -- $(catalog orion-50s-xl orion-50-xl orion-38)
MR1=$1 ISP1=$2 MR2=$3 ISP2=$4 MR3=$5 ISP3=$6

# --- 'max' and 'half' in every mass-fraction list (fly, converge, sweep, report)
expect 0 "" "$APOGEE" fly --mr max,max,half --json
json_check "all(abs(a - b) < 1e-12 * b for a, b in zip(j['stage_mr'], [$MR1, $MR2, $MR3 / 2]))"
expect 0 "" "$APOGEE" fly --mr " half , 10,max" --json
json_check "all(abs(a - b) < 1e-12 * b for a, b in zip(j['stage_mr'], [$MR1 / 2, 10, $MR3]))"
expect 0 "" "$APOGEE" converge --mr half,max,max --dt 0.5 --json
expect 0 "" "$APOGEE" sweep --mr half,max,max --mr3 half:max:4 --json --quiet
# stage 3 over half:max:4 is 4.045, 8.045 and 8.0905: three flights
json_check "abs(j['best']['stage_mr'][0] - $MR1 / 2) < 1e-9 and len(j['flights']) == 3"
expect 2 "--mr: stage 2: 'maxi' is not a finite number, 'max' or 'half'" "$APOGEE" fly --mr max,maxi,half

# --- --accuracy M: dopri5 at the tolerances it found (said on stderr, used in the JSON);
# the converged apogee is 1,145,320.541 m (RK4 at dt 0.001 s, README / MODEL.md)
expect 0 "apogee: --accuracy 1 m: dopri5 rtol" "$APOGEE" fly --accuracy 1 --json
json_check "j['method'] == 'dopri5' and abs(j['apogee_m'] - 1145320.541) <= 1"
expect 0 "apogee: --accuracy 0.001 m: dopri5 rtol" "$APOGEE" fly --accuracy 0.001 --json
json_check "j['method'] == 'dopri5' and abs(j['apogee_m'] - 1145320.541) <= 1e-3"
expect 0 "" "$APOGEE" sweep --mr3 half:max:4 --accuracy 10 --json --quiet
[ -s "$SCRATCH/err" ] && fail "sweep --quiet --accuracy wrote to stderr: $(cat "$SCRATCH/err")"
json_check "len(j['flights']) == 3"
expect 2 "--accuracy picks dopri5's tolerances; euler steps at a fixed --dt" "$APOGEE" fly --accuracy 1 --method euler
expect 2 "--accuracy and --rtol/--atol both set dopri5's tolerances" "$APOGEE" sweep --accuracy 1 --atol 1e-3
expect 2 "--accuracy: '0' is not a distance in metres (a positive number without a unit" "$APOGEE" fly --accuracy 0
expect 2 "--accuracy: '1m' is not a distance in metres" "$APOGEE" fly --accuracy 1m
expect 2 "no tolerance puts the apogee within 1e-09 m: the finest, rtol 1e-13 and 1e-14" "$APOGEE" fly --accuracy 1e-9
expect 2 "the flight reaches no apogee before the 1000000 s cap (gravity: none)" "$APOGEE" fly --gravity none --accuracy 1
# a launch into the ground impacts at once (0 s): reported as such by every method, not
# refused for a time step longer than the (empty) flight, the pilot's 0.1 s
for m in euler dopri5; do
	expect 0 "" "$APOGEE" fly --method "$m" --flight_path_angle_deg -10 --speed_mps 1000
	out_has "Crash time:           0.00 s at 1000.0 m/s"
done
# without --t-max the flight runs to the cap: the fix to name is --t-max, not --dt
expect 2 "with --gravity none nothing brings the vehicle down" "$APOGEE" fly --gravity none
grep -qF "give --t-max" "$SCRATCH/err" || fail "fly --gravity none does not name --t-max: $(cat "$SCRATCH/err")"
expect 2 "the vehicle escapes" "$APOGEE" fly --accuracy 1 --payload 1

# --- unit suffixes in any case; a bad one names the file, the line, the key and the valid keys
expect 0 "" "$APOGEE" motors --vehicle "$FIX/unit-case.ini" --json
json_check "abs(j['stages'][0]['avg_thrust_n'] - 20000) < 1e-9 and abs(j['stages'][0]['propellant_kg'] - 350) < 1e-12"
# a motor without a total impulse: thrust x burn time (20 kN x 40 s); no length: null
json_check "abs(j['stages'][0]['total_impulse_n_s'] - 800000) < 1e-6 and j['stages'][0]['total_impulse_derived'] is True"
json_check "abs(j['stages'][0]['isp_s'] - 800000 / (350 * 9.80665)) < 1e-9 and j['stages'][0]['length_m'] is None"
expect 0 "" "$APOGEE" motors --vehicle "$FIX/unit-case.ini"
out_has "0.800*"
grep -q '^1 .* 0\.600 *-$' "$SCRATCH/out" || fail "an unknown length is not shown as '-': $(cat "$SCRATCH/out")"
grep -q ' 0\.000' "$SCRATCH/out" && fail "a custom motor shows 0.000: $(cat "$SCRATCH/out")"
expect 2 "bad-unit.ini:12: key 'avg_thrust_kgf': unknown unit 'kgf' (expected avg_thrust_lbf, avg_thrust_n or avg_thrust_kn" \
	"$APOGEE" fly --vehicle "$FIX/bad-unit.ini"
printf '[vehicle]\nname = x\npayload_g = 3\n' >"$SCRATCH/payload-g.ini"
expect 2 "payload-g.ini:3: key 'payload_g': unknown unit 'g' (expected payload_kg or payload_lbm" \
	"$APOGEE" fly --vehicle "$SCRATCH/payload-g.ini"

# --- a misspelt motor lists the catalog and suggests the nearest name
expect 2 "misspelt-motor.ini:10: stage 2: no motor 'orion-50'" "$APOGEE" fly --vehicle "$FIX/misspelt-motor.ini"
expect 2 "did you mean 'orion-50-xl'? (known motors: orion-38, orion-50-xl, orion-50s-xl)" \
	"$APOGEE" fly --vehicle "$FIX/misspelt-motor.ini"
expect 2 "did you mean 'orion-38'?" "$APOGEE" motors Orion-38
expect 2 "(known motors: orion-38, orion-50-xl, orion-50s-xl)" "$APOGEE" motors xyz
grep -q "did you mean" "$SCRATCH/err" && fail "a suggestion for a name like none: $(cat "$SCRATCH/err")"
expect 2 "give either --vehicle or motor names" "$APOGEE" motors --vehicle pegasus-xl orion-38

# --- specific impulse against the catalog: total impulse / (propellant mass g0)
expect 0 "" "$APOGEE" motors --json
json_check "all(abs(s['isp_s'] - w) < 1e-9 * w for s, w in zip(j['stages'], [$ISP1, $ISP2, $ISP3]))"
json_check "all(s['total_impulse_derived'] is False for s in j['stages'])"
expect 0 "" "$APOGEE" motors
out_has "Isp"
for w in $ISP1 $ISP2 $ISP3; do out_has " $(printf '%.1f' "$w") "; done
expect 0 "" "$APOGEE" motors orion-38 orion-50-xl --json
json_check "[m['motor'] for m in j['motors']] == ['Orion 38', 'Orion 50 XL'] and abs(j['motors'][0]['isp_s'] - $ISP3) < 1e-9 * $ISP3"
json_check "abs(j['motors'][1]['mr_max'] - $MR2) < 1e-12 * $MR2"

# --- every command's --help: no option listed twice, and what it lists it accepts
for c in motors fly sweep converge interactive report; do
	expect 0 "" "$APOGEE" "$c" --help
	python3 - "$SCRATCH/out" >"$SCRATCH/dups" <<'PY' || fail "$c --help lists an option twice: $(cat "$SCRATCH/dups")"
import re, sys
seen = {}
for line in open(sys.argv[1]):
    for opt in re.findall(r"(?:^|,)\s+(--[a-z][a-z0-9-]*|-[a-z])\b", line):
        seen[opt] = seen.get(opt, 0) + 1
dups = [o for o, n in seen.items() if n > 1]
print(" ".join(dups))
sys.exit(1 if dups else 0)
PY
done
expect 2 "--atol is not an option here" "$APOGEE" converge --method dopri5 --atol 1e-6
expect 2 "the time step is asked for" "$APOGEE" interactive --dt 0.1
expect 0 "" "$APOGEE" converge --help
out_has "--rtol LIST       dopri5"
grep -q -- "--dt S " "$SCRATCH/out" && fail "converge --help lists the single-value --dt"

# --- report: the common options override the definition
SMALL="$FIX/small-report.ini"
expect 0 "" "$APOGEE" report "$SMALL" -o "$SCRATCH/base" --quiet
expect 0 "" "$APOGEE" report "$SMALL" -o "$SCRATCH/light" --quiet --payload 1000 --mr max,max,half --dt 0.1 --t-max 5000
cp "$SCRATCH/light/data/summary.json" "$SCRATCH/out"
# a third of the payload flies higher (the definition's vehicle carries 3000 kg)
json_check "j['apogee_m'] > json.load(open('$SCRATCH/base/data/summary.json'))['apogee_m'] + 1e5"
json_check "j['payload_kg'] == 1000 and j['dt_s'] == 0.1 and abs(j['stage_mr'][2] - $MR3 / 2) < 1e-9"
grep -qF -- "--payload 1000 --mr max,max,half --dt 0.1 --t-max 5000" "$SCRATCH/light/index.html" ||
	fail "the report's command does not reproduce the overrides"
expect 0 "" "$APOGEE" report "$SMALL" -o "$SCRATCH/one" --quiet --vehicle "$FIX/single-stage.ini" \
	--method dopri5 --rtol 1e-8 --atol 1e-5 --no-drag --gravity uniform
cp "$SCRATCH/one/data/summary.json" "$SCRATCH/out"
json_check "j['stage_mr'] == [5] and j['method'] == 'dopri5' and j['rtol'] == 1e-8 and j['atol'] == 1e-5"
json_check "j['drag'] is False and j['gravity'] == 'uniform'"
expect 2 "--payload: -1 kg must be a positive mass" "$APOGEE" report "$SMALL" --payload -1
expect 2 "--mr: 2 mass fractions given" "$APOGEE" report "$SMALL" -o "$SCRATCH/x" --mr 1,2 --quiet
expect 2 "--dt: time step 0 s must be positive" "$APOGEE" report --dt 0
expect 2 "misspelt-motor.ini:10: stage 2: no motor 'orion-50'" \
	"$APOGEE" report "$SMALL" -o "$SCRATCH/x" --vehicle "$FIX/misspelt-motor.ini" --quiet
# a definition's mass_fractions may say 'max' and 'half' too
mkdir -p "$SCRATCH/defs"
cp "$top_srcdir/tests/fixtures/script-vehicle.ini" "$SCRATCH/defs/"
sed 's/^dt_s = 0.05$/dt_s = 0.05\nmass_fractions = max, half, max/' "$SMALL" >"$SCRATCH/defs/half.ini"
expect 0 "" "$APOGEE" report "$SCRATCH/defs/half.ini" -o "$SCRATCH/half" --quiet
cp "$SCRATCH/half/data/summary.json" "$SCRATCH/out"
json_check "abs(j['stage_mr'][1] - $MR2 / 2) < 1e-9"

# --- the closing line: the folder (absolute), what it holds, the time
expect 0 "" "$APOGEE" report "$SMALL" -o "$SCRATCH/base" --format png,svg
python3 - "$SCRATCH/err" "$SCRATCH/base" <<'PY' || fail "report's closing line: $(cat "$SCRATCH/err")"
import os, re, sys
line = open(sys.argv[1]).read().strip().splitlines()[-1]
out = os.path.abspath(sys.argv[2])
m = re.fullmatch(r"apogee: wrote (/\S+)/ \((.*)\) in [0-9.]+ m?s", line)
# a figure's phone-sized variant (NAME-narrow.png) is the same figure
figs = {re.sub(r"-narrow$", "", os.path.splitext(f)[0]) for f in os.listdir(os.path.join(out, "figures"))}
want = "index.html, report.css, report.pdf, %d figures in %s, %d data files" % (
    len(figs), "/".join(sorted({os.path.splitext(f)[1][1:] for f in os.listdir(os.path.join(out, "figures"))})),
    len(os.listdir(os.path.join(out, "data"))))
sys.exit(0 if m and m.group(1) == out and m.group(2) == want else 1)
PY
# a relative -o is printed absolute
(cd "$SCRATCH" && "$APOGEE" report "$SMALL" -o ./rel 2>"$SCRATCH/err" >/dev/null) || fail "report -o ./rel"
grep -qF "apogee: wrote $(cd "$SCRATCH" && pwd -P)/rel/ (" "$SCRATCH/err" ||
	fail "a relative folder is not printed absolute: $(cat "$SCRATCH/err")"

# --- every report-definition key is documented: in the README's table and in paper.ini
# (the keys are the definition loader's own list, from its unknown-key messages)
printf '[bogus]\nzzz = 1\n' >"$SCRATCH/keys.ini"
expect 2 "unknown section [bogus]" "$APOGEE" report "$SCRATCH/keys.ini"
cp "$SCRATCH/err" "$SCRATCH/sections"
for sec in $(grep -o '\[[a-z ]*\]' "$SCRATCH/sections" | grep -v bogus | tr ' ' '_'); do
	sec=$(echo "$sec" | tr '_' ' ' | tr -d '[]')
	# [dispersion]'s keys are open-ended (the inputs' names, bound on the vehicle): its fixed
	# keys are checked below against the README and reports/dispersion.ini instead
	[ "$sec" = dispersion ] && continue
	# [requirements] takes requirement ids, not keys: README's "Requirements" documents it
	[ "$sec" = requirements ] && continue
	printf '[%s]\nzzz = 1\n' "$sec" >"$SCRATCH/keys.ini"
	expect 2 "unknown key 'zzz' in [$sec]" "$APOGEE" report "$SCRATCH/keys.ini"
	python3 - "$sec" "$SCRATCH/err" "$top_srcdir/README.md" "$top_srcdir/reports/paper.ini" >"$SCRATCH/undoc" <<'PY' ||
import re, sys
sec, err, readme, ini = sys.argv[1:]
listed = re.search(r"\(expected (.*)\)", open(err).read()).group(1)
keys = [k for k in re.split(r", | or ", listed) if k and k != "..."]
doc = open(readme).read().partition("## Report definitions")[2].split("\n## ")[0]
table, cur = {}, None
for row in doc.splitlines():
    cells = [c.strip() for c in row.strip().strip("|").split("|")] if row.startswith("|") else []
    if len(cells) < 2:
        continue
    m = re.fullmatch(r"`\[(.*)\]`", cells[0])
    cur = m.group(1) if m else cur
    table.setdefault(cur, set()).update(re.findall(r"`([a-z0-9_]+)`", cells[1]))
ini_keys, cur = {}, None
for line in open(ini):
    m = re.match(r"\[(.*)\]", line)
    cur = m.group(1) if m else cur
    m = re.match(r"[;#]?\s*([a-z0-9_]+)\s*=", line)
    if m:
        ini_keys.setdefault(cur, set()).add(m.group(1))
missing = [k + " (README)" for k in keys if k not in table.get(sec, ())]
missing += [k + " (paper.ini)" for k in keys if k not in ini_keys.get(sec, ())]
print(" ".join(missing))
sys.exit(1 if missing else 0)
PY
		fail "[$sec] keys not documented: $(cat "$SCRATCH/undoc")"
done
grep -qF '[dispersion]' "$SCRATCH/sections" || fail "the unknown-section message lacks [dispersion]"
for key in samples seed threshold.NAME method dt_s rtol atol; do
	sed -n '/^\[dispersion\]/,$p' "$top_srcdir/reports/dispersion.ini" | grep -q "^;.*\b${key%.NAME}\b" ||
		fail "reports/dispersion.ini does not document [dispersion]'s $key"
	python3 - "$key" "$top_srcdir/README.md" <<'PY' || fail "the README's Report definitions table lacks [dispersion]'s $key"
import sys
doc = open(sys.argv[2]).read().partition("## Report definitions")[2].split("\n## ")[0]
rows = [r for r in doc.splitlines() if r.startswith("|")]
i = [k for k, r in enumerate(rows) if r.startswith("| `[dispersion]`")]
sys.exit(0 if i and any("`%s" % sys.argv[1].split(".")[0] in r for r in rows[i[0]:i[0] + 2]) else 1)
PY
done

# --- ./bootstrap's autoreconf: no autoconf warning (AC_USE_SYSTEM_EXTENSIONS before LT_INIT)
if command -v autoconf >/dev/null && [ -f "$top_srcdir/aclocal.m4" ]; then
	mkdir -p "$SCRATCH/ac"
	(cd "$SCRATCH/ac" && autoconf -Wall -I "$top_srcdir" -o configure "$top_srcdir/configure.ac") >"$SCRATCH/ac.log" 2>&1 ||
		fail "autoconf failed: $(cat "$SCRATCH/ac.log")"
	grep -i "warn" "$SCRATCH/ac.log" && fail "autoconf warns: $(cat "$SCRATCH/ac.log")"
	checks=$((checks + 1))
fi

finish
