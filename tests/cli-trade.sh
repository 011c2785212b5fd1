#!/bin/sh
# cli-trade.sh: `apogee trade` and `apogee optimize` end to end: help, JSON keys, a trade
# factor against a central difference of two `apogee fly` runs made here, the paper's
# Fig. 8 ratio (about 3.5), the paper's best vehicle found by the optimiser, and bad
# input refused with exit 2 and a message naming it.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON output"; exit 99; }

expect 0 "" "$APOGEE" --help
out_has "  trade "
out_has "  optimize "
for c in trade optimize; do
	expect 0 "" "$APOGEE" "$c" --help
	out_has "Usage: apogee $c"
done

# --- trade: the table, the ratio line, the JSON keys
expect 0 "" "$APOGEE" trade
out_has "stage3.inert_kg"
out_has "Stage 3 inert mass costs 3."
expect 0 "" "$APOGEE" trade --json
for k in payload_m_per_kg stage1_inert_m_per_kg stage1_propellant_m_per_kg stage1_thrust_m_per_n \
	stage1_burn_time_m_per_s stage3_inert_m_per_kg cd_scale_m_per_unit; do
	json_check "'$k' in j['apogee']"
done
json_check "'perigee' not in j and 'altitude_m_per_m' not in j['apogee']"
json_check "j['method'] == 'dopri5' and j['rtol'] == 1e-12"
json_check "all(s['converged'] and s['agreement'] <= 1e-4 for s in j['steps'].values())"
# the paper's Fig. 8: stage 3's kilogram costs about 3.5 of stage 1's (3 to 4, same sign)
json_check "j['apogee']['stage1_inert_m_per_kg'] < 0 and j['apogee']['stage3_inert_m_per_kg'] < 0"
json_check "3 <= j['apogee']['stage3_inert_m_per_kg'] / j['apogee']['stage1_inert_m_per_kg'] <= 4"
json_check "abs(j['inert_ratio_last_over_first'] - j['apogee']['stage3_inert_m_per_kg'] / j['apogee']['stage1_inert_m_per_kg']) < 1e-12"
cp "$SCRATCH/out" "$SCRATCH/trade.json"
# the payload's factor against two flights 2 kg apart, flown here
for p in 2999 3001; do
	expect 0 "" "$APOGEE" fly --method dopri5 --rtol 1e-12 --atol 1e-9 --payload $p --json
	cp "$SCRATCH/out" "$SCRATCH/fly$p.json"
done
python3 -c "
import json, sys
t = json.load(open(sys.argv[1]))['apogee']['payload_m_per_kg']
a = json.load(open(sys.argv[2]))['apogee_m']; b = json.load(open(sys.argv[3]))['apogee_m']
d = (b - a) / 2
sys.exit(0 if abs(t / d - 1) < 1e-4 else 1)" "$SCRATCH/trade.json" "$SCRATCH/fly2999.json" "$SCRATCH/fly3001.json" ||
	fail "trade's payload factor differs from two flights' difference"
# a 3-DOF vehicle: perigee factors and the launch altitude
expect 0 "" "$APOGEE" trade --vehicle pegasus-xl-air-launch --json
json_check "'altitude_m_per_m' in j['apogee'] and 'altitude_m_per_m' in j['perigee'] and 'perigee_alt_m' in j['nominal']"
# a 3-DOF flight from the ground: the altitude's difference is one-sided (no flight below
# the surface), against two flights 1 m apart
expect 0 "" "$APOGEE" trade --latitude_deg 28.5 --json
json_check "j['steps']['altitude_m']['one_sided'] and j['steps']['altitude_m']['converged']"
cp "$SCRATCH/out" "$SCRATCH/trade3.json"
for a in 0 1; do
	expect 0 "" "$APOGEE" fly --latitude_deg 28.5 --altitude_m $a --method dopri5 --rtol 1e-12 --atol 1e-9 --json
	cp "$SCRATCH/out" "$SCRATCH/alt$a.json"
done
python3 -c "
import json, sys
t = json.load(open(sys.argv[1]))['apogee']['altitude_m_per_m']
d = json.load(open(sys.argv[3]))['apogee_m'] - json.load(open(sys.argv[2]))['apogee_m']
sys.exit(0 if abs(t / d - 1) < 1e-3 else 1)" "$SCRATCH/trade3.json" "$SCRATCH/alt0.json" "$SCRATCH/alt1.json" ||
	fail "trade's altitude factor differs from two flights' difference"
expect 2 "unexpected argument 'x'" "$APOGEE" trade x
expect 2 "--rtol" "$APOGEE" trade --rtol 0

# --- optimize: the paper's best vehicle from the grid's middle
expect 0 "" "$APOGEE" optimize --maximize apogee_m --vary mr1,mr2,mr3 --json
json_check "all(k in j for k in ('inputs', 'outputs', 'evaluations', 'iterations', 'active'))"
json_check "abs(j['inputs']['mr1'] / 14.8073 - 1) < 1e-4 and abs(j['inputs']['mr2'] / 11.5534 - 1) < 1e-4"
json_check "abs(j['inputs']['mr3'] / 8.0905 - 1) < 1e-4 and abs(j['outputs']['apogee_m'] - 1145320.5) < 1"
json_check "j['active'] == [] and j['feasible'] and j['evaluations'] > j['iterations'] > 0"
# the optimum is flown whole: its design loads are there unconstrained too (the paper's
# best flight: Mach 8.155 on the ascent, within 1e-3 of reference/paper.ini's 8.155)
json_check "all(j['outputs'][k] is not None for k in ('q_max_ascent_pa', 'accel_max_ascent_g0', 'mach_max_ascent'))"
json_check "abs(j['outputs']['mach_max_ascent'] - 8.155) < 1e-3 and j['outputs']['apogee_m'] == j['objective']"
expect 0 "" "$APOGEE" optimize --maximize apogee_m --vary mr1,mr2,mr3
out_has "(at high)"
out_has "Evaluations: "
# a constraint that binds: the dynamic pressure capped below the best vehicle's 100.65 kPa
expect 0 "" "$APOGEE" optimize --maximize apogee_m --vary mr1,mr2,mr3 --constraint 'q_max_ascent_pa <= 100000' --json
json_check "j['active'] == ['q_max_ascent_pa <= 100000'] and j['outputs']['q_max_ascent_pa'] <= 100000 * (1 + 1e-6)"
json_check "j['outputs']['apogee_m'] < 1145320"
# an unreachable one: exit 1
expect 1 "satisfies the constraints" "$APOGEE" optimize --maximize apogee_m --vary mr3 --constraint 'apogee_m >= 5e6'

# --- bad input: exit 2, the message names it
expect 2 "--maximize 'foo': unknown output" "$APOGEE" optimize --maximize foo --vary mr1
expect 2 "apogee_m, t_apogee_s" "$APOGEE" optimize --maximize foo --vary mr1
expect 2 "--maximize KEY is required" "$APOGEE" optimize --vary mr1
expect 2 "--vary is required" "$APOGEE" optimize --maximize apogee_m
expect 2 "unknown input 'bogus'" "$APOGEE" optimize --maximize apogee_m --vary bogus=1:2
expect 2 "LO 5 is not below HI 4" "$APOGEE" optimize --maximize apogee_m --vary payload_kg=5:4
expect 2 "LO 4 is not below HI 4" "$APOGEE" optimize --maximize apogee_m --vary payload_kg=4:4
expect 2 "1 < LO < HI <= 8.0905" "$APOGEE" optimize --maximize apogee_m --vary mr3=1:9
expect 2 "mr1 to mr3" "$APOGEE" optimize --maximize apogee_m --vary mr4
expect 2 "write the bounds as LO:HI" "$APOGEE" optimize --maximize apogee_m --vary payload_kg=5
expect 2 "'mr1' is given twice" "$APOGEE" optimize --maximize apogee_m --vary mr1,mr1
expect 2 "--constraint 'apogee_m = 5': expected 'KEY >= VALUE'" "$APOGEE" optimize --maximize apogee_m --vary mr1 \
	--constraint 'apogee_m = 5'
expect 2 "unknown output 'apogee'" "$APOGEE" optimize --maximize apogee_m --vary mr1 --constraint 'apogee >= 5'
expect 2 "'x' is not a finite number" "$APOGEE" optimize --maximize apogee_m --vary mr1 --constraint 'apogee_m >= x'
expect 2 "--max-evals 3" "$APOGEE" optimize --maximize apogee_m --vary mr1 --max-evals 3

# a nominal flight with no apogee (it never lifts off, or stops first): no factor can be
# taken, so none is printed as nan with exit 0
expect 2 "the nominal flight reaches no apogee (it ends: no_liftoff)" "$APOGEE" trade --payload 1e9
expect 2 "the nominal flight reaches no apogee (it ends: t_max)" "$APOGEE" trade --gravity none --t-max 100

finish
