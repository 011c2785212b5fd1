#!/bin/sh
# cli-errors.sh: every bad input gets a clear message and exit status 2, a failed write
# gets status 1, and no half-written output replaces a good one.
. "${top_srcdir:-.}/tests/lib.sh"

# --- mass fractions
expect 2 "stage 1 mass fraction 15.4 exceeds the motor's maximum 14.8073" "$APOGEE" fly --mr 15.4,11,8
expect 2 "stage 2 mass fraction 1 must be greater than 1" "$APOGEE" fly --mr 14,1,8
expect 2 "stage 3 mass fraction 0.5 must be greater than 1" "$APOGEE" fly --mr 14,11,0.5
expect 2 "2 mass fractions given; the vehicle 'Pegasus XL (wingless)' has 3 stages" "$APOGEE" fly --mr 14,11
expect 2 "4 mass fractions given" "$APOGEE" fly --mr 14,11,8,7
expect 2 "'abc' is not a finite number" "$APOGEE" fly --mr 14,abc,8
expect 2 "'nan' is not a finite number" "$APOGEE" fly --mr 14,nan,8
expect 2 "is not a comma-separated list" "$APOGEE" fly --mr 14,,8

# --- numbers: garbage, NaN, inf, out of range
for bad in 0 -1; do
	expect 2 "--dt: time step $bad s must be positive" "$APOGEE" fly --dt "$bad"
done
for bad in nan inf 1e999 abc 0.01x ""; do
	expect 2 "--dt: '$bad' is not a finite number" "$APOGEE" fly --dt "$bad"
done
expect 2 "--payload: 0 kg must be a positive mass" "$APOGEE" fly --payload 0
expect 2 "--payload: -5 kg must be a positive mass" "$APOGEE" fly --payload -5
expect 2 "--t-max: 0 s must be positive" "$APOGEE" fly --t-max 0
expect 2 "--sample: -1 s must be positive" "$APOGEE" fly --sample -1
expect 2 "--gravity: 'flat' is not a gravity model" "$APOGEE" fly --gravity flat
expect 2 "--dt: -0.1 must be positive (a time step in s)" "$APOGEE" converge --dt 0.1,-0.1
expect 2 "--threads: '0' is not a whole number" "$APOGEE" sweep --threads 0

expect 2 "--method: 'heun' is not a method" "$APOGEE" fly --method heun
expect 2 "--rtol: 0 must be positive" "$APOGEE" fly --rtol 0
expect 2 "--rtol: 2 must be positive and below 1" "$APOGEE" fly --rtol 2
expect 2 "--atol: 'x' is not a finite number" "$APOGEE" fly --atol x
expect 2 "--density-interp: 'cubic'" "$APOGEE" fly --density-interp cubic
expect 2 "--atmosphere: '../x' is not an atmosphere" "$APOGEE" fly --atmosphere ../x
expect 2 "mars.csv: cannot open" "$APOGEE" fly --atmosphere mars
expect 2 "dopri5 has no time step" "$APOGEE" converge --method dopri5 --dt 0.1
expect 2 "--rtol takes a list with --method dopri5 only" "$APOGEE" converge --rtol 1e-6

# --- ranges
expect 2 "MIN 10 is greater than MAX 8" "$APOGEE" sweep --mr1 10:8:1
expect 2 "STEP '0' must be a positive number" "$APOGEE" sweep --mr1 8:10:0
expect 2 "STEP '-0.1' must be a positive number" "$APOGEE" sweep --mr2 half:max:-0.1
expect 2 "exceeds the motor's maximum 8.0905" "$APOGEE" sweep --mr3 half:9:1
expect 2 "the vehicle 'Pegasus XL (wingless)' has only 3 stages" "$APOGEE" sweep --mr4 5
expect 2 "add --yes" "$APOGEE" sweep --mr1 half:max:0.0001 --mr2 half:max:0.0001

# --- options and commands
expect 2 "unrecognized option '--bogus'" "$APOGEE" fly --bogus
expect 2 "Try 'apogee fly --help'" "$APOGEE" fly --bogus
expect 2 "option '--dt' requires an argument" "$APOGEE" fly --dt
expect 2 "doesn't allow an argument" "$APOGEE" fly --no-drag=yes
expect 2 "unexpected argument 'extra'" "$APOGEE" fly extra
expect 2 "unknown command 'launch'" "$APOGEE" launch
expect 2 "missing command" "$APOGEE"

# --- data files
expect 2 "data folder '$SCRATCH/none' does not exist" "$APOGEE" fly --data-dir "$SCRATCH/none"
expect 2 "no-such-vehicle.ini: cannot open" "$APOGEE" fly --vehicle no-such-vehicle
expect 2 "malformed.ini:4: malformed line" "$APOGEE" fly --vehicle "$FIX/malformed.ini"
expect 2 "bad-key.ini:5: unknown key 'paylod_lbm'" "$APOGEE" fly --vehicle "$FIX/bad-key.ini"
expect 2 "missing-motor.ini:10: stage 2:" "$APOGEE" fly --vehicle "$FIX/missing-motor.ini"
expect 2 "mr-too-high.ini:8: stage 1 mass fraction 15.4 exceeds the motor's maximum 8.0905" \
	"$APOGEE" fly --vehicle "$FIX/mr-too-high.ini"

# a copy of the data folder with a broken atmosphere and a broken drag table
cp -R "$top_srcdir/data" "$SCRATCH/data"
chmod -R u+w "$SCRATCH/data"
sed 's/^300,1.916e-11/300,1.916e-1l/' "$top_srcdir/data/atmosphere/paper.csv" >"$SCRATCH/data/atmosphere/paper.csv"
line=$(grep -n '^300,' "$SCRATCH/data/atmosphere/paper.csv" | cut -d: -f1)
expect 2 "paper.csv:$line: column 2: '1.916e-1l' is not a finite number" "$APOGEE" fly --data-dir "$SCRATCH/data"
cp "$top_srcdir/data/atmosphere/paper.csv" "$SCRATCH/data/atmosphere/paper.csv"
sed 's/^1.174342105,/1.1,/' "$top_srcdir/data/aero/v2.csv" >"$SCRATCH/data/aero/v2.csv"
line=$(grep -n '^1.1,' "$SCRATCH/data/aero/v2.csv" | cut -d: -f1)
expect 2 "v2.csv:$line: first column 1.1 is not greater than the previous row's" "$APOGEE" fly --data-dir "$SCRATCH/data"
rm "$SCRATCH/data/aero/v2.csv"
expect 2 "v2.csv: cannot open" "$APOGEE" fly --data-dir "$SCRATCH/data"
rm "$SCRATCH/data/motors/orion-38.ini"
expect 2 "no motor 'orion-38': $SCRATCH/data/motors/orion-38.ini does not exist" "$APOGEE" motors --data-dir "$SCRATCH/data"

# --- output that cannot be written: status 1, and nothing lost
if [ -w /dev/full ]; then
	"$APOGEE" fly >/dev/full 2>"$SCRATCH/err"
	[ $? -eq 1 ] || fail "fly > /dev/full should exit 1"
	grep -q "write error" "$SCRATCH/err" || fail "fly > /dev/full: no message"
	"$APOGEE" motors --json >/dev/full 2>/dev/null
	[ $? -eq 1 ] || fail "motors --json > /dev/full should exit 1"
fi
echo "previous trace" >"$SCRATCH/keep.csv"
expect 2 "exceeds" "$APOGEE" fly --mr 15.4,11,8 --csv "$SCRATCH/keep.csv"
[ "$(cat "$SCRATCH/keep.csv")" = "previous trace" ] || fail "a failed fly replaced the previous CSV"
touch "$SCRATCH/a-file"
expect 1 "a-file/trace.csv: cannot create" "$APOGEE" fly --csv "$SCRATCH/a-file/trace.csv"
expect 1 "cannot create" "$APOGEE" sweep --mr3 5:6:1 --csv "$SCRATCH/no-dir/sweep.csv" --quiet
ls "$SCRATCH" | grep -q '\.tmp-' && fail "a temporary file was left behind"

finish
