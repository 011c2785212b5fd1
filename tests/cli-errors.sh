#!/bin/sh
# cli-errors.sh: every bad input gets a clear message and exit status 2, a failed write
# gets status 1, and no half-written output replaces a good one.
. "${top_srcdir:-.}/tests/lib.sh"

# Each kind of bad input runs once through bad(): status 2, a message naming the file,
# line or value, nothing on stdout, and the output it was given untouched: the commands
# name "$OUT/kept.csv" (an existing file) with --csv or "$OUT/report" with -o, and after
# the run $OUT must hold kept.csv alone, unchanged (no new file, no temporary).
OUT="$SCRATCH/o"
kinds=0
bad() {
	kind=$1 bad_needle=$2
	shift 2
	kinds=$((kinds + 1))
	rm -rf "$OUT"
	mkdir "$OUT"
	echo "previous output" >"$OUT/kept.csv"
	# a bound, so that an input that used to be read forever (/dev/zero) fails, not hangs
	command -v timeout >/dev/null && set -- timeout 120 "$@"
	expect 2 "$bad_needle" "$@"
	[ -s "$SCRATCH/out" ] && fail "$kind: printed on stdout: $(head -c 200 "$SCRATCH/out")"
	[ "$(ls -A "$OUT")" = kept.csv ] || fail "$kind: left in the output folder: $(ls -A "$OUT" | tr '\n' ' ')"
	[ "$(cat "$OUT/kept.csv")" = "previous output" ] || fail "$kind: replaced the previous output"
}
K="$OUT/kept.csv"

# --- mass fractions
bad "MR above the motor's maximum" "stage 1 mass fraction 15.4 exceeds the motor's maximum 14.8073" \
	"$APOGEE" fly --csv "$K" --mr 15.4,11,8
bad "MR of 1" "stage 2 mass fraction 1 must be greater than 1" "$APOGEE" fly --csv "$K" --mr 14,1,8
bad "MR below 1" "stage 3 mass fraction 0.5 must be greater than 1" "$APOGEE" fly --csv "$K" --mr 14,11,0.5
bad "too few MRs" "2 mass fractions given; the vehicle 'Pegasus XL (wingless)' has 3 stages" \
	"$APOGEE" fly --csv "$K" --mr 14,11
bad "too many MRs" "4 mass fractions given" "$APOGEE" fly --csv "$K" --mr 14,11,8,7
bad "MR not a number" "'abc' is not a finite number" "$APOGEE" fly --csv "$K" --mr 14,abc,8
bad "MR NaN" "'nan' is not a finite number" "$APOGEE" fly --csv "$K" --mr 14,nan,8
bad "MR list with a hole" "is not a comma-separated list" "$APOGEE" fly --csv "$K" --mr 14,,8

# --- numbers: garbage, NaN, inf, out of range
for bad in 0 -1; do
	bad "--dt $bad" "--dt: time step $bad s must be positive" "$APOGEE" fly --csv "$K" --dt "$bad"
done
for bad in nan inf 1e999 abc 0.01x ""; do
	bad "--dt '$bad'" "--dt: '$bad' is not a finite number" "$APOGEE" fly --csv "$K" --dt "$bad"
done
bad "--payload 0" "--payload: 0 kg must be a positive mass" "$APOGEE" fly --csv "$K" --payload 0
bad "--payload -5" "--payload: -5 kg must be a positive mass" "$APOGEE" fly --csv "$K" --payload -5
bad "--t-max 0" "--t-max: 0 s must be positive" "$APOGEE" fly --csv "$K" --t-max 0
bad "--sample -1" "--sample: -1 s must be positive" "$APOGEE" fly --csv "$K" --sample -1
bad "--gravity flat" "--gravity: 'flat' is not a gravity model" "$APOGEE" fly --csv "$K" --gravity flat
bad "converge --dt negative" "--dt: -0.1 must be positive (a time step in s)" \
	"$APOGEE" converge --csv "$K" --dt 0.1,-0.1
bad "--threads 0" "--threads: '0' is not a whole number" "$APOGEE" sweep --csv "$K" --threads 0

bad "--method heun" "--method: 'heun' is not a method" "$APOGEE" fly --csv "$K" --method heun
bad "--rtol 0" "--rtol: 0 must be positive" "$APOGEE" fly --csv "$K" --rtol 0
bad "--rtol 2" "--rtol: 2 must be positive and below 1" "$APOGEE" fly --csv "$K" --rtol 2
bad "--atol x" "--atol: 'x' is not a finite number" "$APOGEE" fly --csv "$K" --atol x
bad "--density-interp cubic" "--density-interp: 'cubic'" "$APOGEE" fly --csv "$K" --density-interp cubic
bad "--atmosphere ../x" "--atmosphere: '../x' is not an atmosphere" "$APOGEE" fly --csv "$K" --atmosphere ../x
bad "--atmosphere /abs" "--atmosphere: '/etc/passwd' is not an atmosphere" \
	"$APOGEE" fly --csv "$K" --atmosphere /etc/passwd
bad "--atmosphere unknown" "mars.csv: cannot open" "$APOGEE" fly --csv "$K" --atmosphere mars
bad "converge dopri5 --dt" "dopri5 has no time step" "$APOGEE" converge --csv "$K" --method dopri5 --dt 0.1
bad "converge --rtol list" "--rtol takes a list with --method dopri5 only" "$APOGEE" converge --csv "$K" --rtol 1e-6

# --- ranges
bad "range MIN > MAX" "MIN 10 is greater than MAX 8" "$APOGEE" sweep --csv "$K" --mr1 10:8:1
bad "range STEP 0" "STEP '0' must be a positive number" "$APOGEE" sweep --csv "$K" --mr1 8:10:0
bad "range STEP negative" "STEP '-0.1' must be a positive number" "$APOGEE" sweep --csv "$K" --mr2 half:max:-0.1
bad "range above the maximum" "exceeds the motor's maximum 8.0905" "$APOGEE" sweep --csv "$K" --mr3 half:9:1
bad "range of a missing stage" "the vehicle 'Pegasus XL (wingless)' has only 3 stages" \
	"$APOGEE" sweep --csv "$K" --mr4 5
bad "long sweep without --yes" "add --yes" \
	"$APOGEE" sweep --csv "$K" --mr1 half:max:0.0001 --mr2 half:max:0.0001
# an estimate past int range printed "-2147483648 h" (undefined behaviour); it is clamped
bad "sweep estimate of centuries" "estimated to take more than 10 years; add --yes" \
	"$APOGEE" sweep --csv "$K" --dt 0.0001 --mr1 half:max:0.00001 --mr2 half:max:0.00001

# --- options and commands
bad "unknown option" "unrecognized option '--bogus'" "$APOGEE" fly --csv "$K" --bogus
bad "unknown option's hint" "Try 'apogee fly --help'" "$APOGEE" fly --csv "$K" --bogus
bad "missing option argument" "option '--dt' requires an argument" "$APOGEE" fly --csv "$K" --dt
bad "argument to a flag" "doesn't allow an argument" "$APOGEE" fly --csv "$K" --no-drag=yes
bad "extra argument" "unexpected argument 'extra'" "$APOGEE" fly --csv "$K" extra
bad "unknown command" "unknown command 'launch'" "$APOGEE" launch
bad "missing command" "missing command" "$APOGEE"

# --- data files
bad "no data folder" "data folder '$SCRATCH/none' does not exist" "$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/none"
bad "no vehicle file" "no-such-vehicle.ini: cannot open" "$APOGEE" fly --csv "$K" --vehicle no-such-vehicle
bad "malformed line" "malformed.ini:4: malformed line" "$APOGEE" fly --csv "$K" --vehicle "$FIX/malformed.ini"
bad "unknown vehicle key" "bad-key.ini:5: unknown key 'paylod_lbm'" "$APOGEE" fly --csv "$K" --vehicle "$FIX/bad-key.ini"
bad "unknown motor" "missing-motor.ini:10: stage 2:" "$APOGEE" fly --csv "$K" --vehicle "$FIX/missing-motor.ini"
bad "vehicle MR too high" "mr-too-high.ini:8: stage 1 mass fraction 15.4 exceeds the motor's maximum 8.0905" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/mr-too-high.ini"

# --- inputs that are not regular files: an error naming them, never an endless read
bad "vehicle /dev/zero" "/dev/zero: not a regular file (a character device)" "$APOGEE" fly --csv "$K" --vehicle /dev/zero
bad "vehicle /dev/null" "/dev/null: not a regular file (a character device)" "$APOGEE" fly --csv "$K" --vehicle /dev/null
bad "vehicle a folder" "$FIX: not a regular file (a folder)" "$APOGEE" fly --csv "$K" --vehicle "$FIX"
mkfifo "$SCRATCH/fifo.ini"
bad "vehicle a FIFO" "fifo.ini: not a regular file (a FIFO)" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/fifo.ini"
bad "report definition /dev/zero" "/dev/zero: not a regular file" "$APOGEE" report /dev/zero -o "$OUT/report"
bad "report definition a folder" "$FIX: not a regular file (a folder)" "$APOGEE" report "$FIX" -o "$OUT/report"
# a folder named like the vehicle in the working directory does not hide data/vehicles/
mkdir -p "$SCRATCH/cwd/pegasus-xl"
(cd "$SCRATCH/cwd" && "$APOGEE" fly >/dev/null 2>&1) || fail "a folder 'pegasus-xl' in the working directory hid the vehicle"
# a file over 16 MiB (sparse: no disk used)
dd if=/dev/null of="$SCRATCH/huge.ini" bs=1 seek=16777217 2>/dev/null
bad "vehicle over 16 MiB" "huge.ini: 16777217 bytes is more than an input file may hold (16777216 bytes)" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/huge.ini"

# --- repeated keys and sections: both lines named
bad "vehicle key twice" "dup-key.ini:6: key 'payload_kg' given twice in [vehicle] (first at line 4)" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/dup-key.ini"
bad "vehicle section twice" "dup-section.ini:9: section [stage 1] given twice (first at line 6)" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/dup-section.ini"
bad "payload in two units" "dup-units.ini:5: the payload is given twice, as 'payload_lbm' (first at line 4)" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/dup-units.ini"
bad "motor key twice in another case" "dup-motor-key.ini:14: key 'burn_time_S' given twice in [motor m] (first at line 11)" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/dup-motor-key.ini"
bad "indented continuation line" "indented.ini:5: indented line: it would continue the value of 'name' (line 4)" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/indented.ini"
bad "report key twice" "dup-report.ini:6: key 'dt_s' given twice in [report] (first at line 4)" \
	"$APOGEE" report "$FIX/dup-report.ini" -o "$OUT/report"
bad "report section twice" "dup-report-section.ini:8: section [grid] given twice (first at line 5)" \
	"$APOGEE" report "$FIX/dup-report-section.ini" -o "$OUT/report"
printf '[vehicle]\npayload_kg = 3000\n\n[stage 01]\nmotor = orion-38\n' >"$SCRATCH/stage01.ini"
bad "stage section spelt [stage 01]" "stage01.ini:5: [stage 01]: write a stage section as [stage N]" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/stage01.ini"

# --- lines: a long one is reported at its own line (inih's buffer used to shift it down)
bad "INI line over 198 bytes" "long-line.ini:3: line of 300 bytes is longer than the 198 an INI line may have" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/long-line.ini"
{ echo '[report]'; printf 'title = %0250d\n' 0; } >"$SCRATCH/long-report.ini"
bad "report line over 198 bytes" "long-report.ini:2: line of 258 bytes" \
	"$APOGEE" report "$SCRATCH/long-report.ini" -o "$OUT/report"
printf '[report]\n[%s]\n' "$(printf '%060d' 0)" >"$SCRATCH/long-section.ini"
bad "section name over 49 bytes" "long-section.ini:2: section name of 60 bytes is longer than the 49" \
	"$APOGEE" report "$SCRATCH/long-section.ini" -o "$OUT/report"

# --- text: UTF-8 only, no NUL or control characters
bad "vehicle not UTF-8" "bad-utf8.ini:3: invalid UTF-8: byte 0xe9 in column 11" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/bad-utf8.ini"
bad "report title cut inside a character" "bad-utf8-report.ini:3: invalid UTF-8: byte 0xc3 in column 12" \
	"$APOGEE" report "$FIX/bad-utf8-report.ini" -o "$OUT/report"
printf '[vehicle]\nname = a\000b\npayload_kg = 1\n' >"$SCRATCH/nul.ini"
bad "NUL byte in a vehicle" "nul.ini:2: NUL byte in column 9" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/nul.ini"
printf '[vehicle]\nname = \033[31mred\npayload_kg = 1\n' >"$SCRATCH/esc.ini"
bad "terminal escape in a vehicle" "esc.ini:2: control character 0x1b in column 8" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/esc.ini"
printf '[vehicle]\nname = \355\240\200\npayload_kg = 1\n' >"$SCRATCH/surrogate.ini"
bad "UTF-8 surrogate" "surrogate.ini:2: invalid UTF-8: byte 0xed" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/surrogate.ini"
printf '[vehicle]\nname = \300\257\npayload_kg = 1\n' >"$SCRATCH/overlong.ini"
bad "overlong UTF-8" "overlong.ini:2: invalid UTF-8: byte 0xc0" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/overlong.ini"
# a name cut at its 127-byte limit loses the whole character that does not fit
run "$APOGEE" fly --json --vehicle "$FIX/long-name.ini"
[ "$status" -eq 0 ] || fail "long-name.ini: exit $status: $(cat "$SCRATCH/err")"
json_check "j['vehicle'] == 'n' * 126"

# --- motors: propellant plus burnout mass at most the loaded mass
bad "motor heavier than loaded" "heavy-motor.ini:6: stage 1: motor 'too heavy': propellant 80 kg plus burnout mass 30 kg is 110 kg, more than the loaded mass 100 kg" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/heavy-motor.ini"
expect 0 "" "$APOGEE" fly --vehicle "$FIX/rounded-motor.ini"

# --- table keys: a name in the data folder or a path below the vehicle's folder
bad "atmosphere through .." "atmos-escape.ini:4: atmosphere: '../../data/atmosphere/paper.csv' leaves the vehicle file's folder" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/atmos-escape.ini"
bad "atmosphere absolute" "atmos-absolute.ini:4: atmosphere: '/etc/passwd' is an absolute path" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/atmos-absolute.ini"
bad "aero through .." "aero-escape.ini:4: aero: '../atmosphere/paper' leaves the vehicle file's folder" \
	"$APOGEE" fly --csv "$K" --vehicle "$FIX/aero-escape.ini"
printf '[vehicle]\npayload_kg = 3000\natmosphere = .paper\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/dot.ini"
bad "atmosphere name starting with ." "dot.ini:3: atmosphere: '.paper' is not a table's name" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/dot.ini"
expect 0 "" "$APOGEE" fly --vehicle "$FIX/local-tables.ini"
out_has "Maximum altitude"

# a copy of the data folder with a broken atmosphere and a broken drag table
cp -R "$top_srcdir/data" "$SCRATCH/data"
chmod -R u+w "$SCRATCH/data"
sed 's/^300,1.916e-11/300,1.916e-1l/' "$top_srcdir/data/atmosphere/paper.csv" >"$SCRATCH/data/atmosphere/paper.csv"
line=$(grep -n '^300,' "$SCRATCH/data/atmosphere/paper.csv" | cut -d: -f1)
bad "atmosphere not a number" "paper.csv:$line: column 2: '1.916e-1l' is not a finite number" \
	"$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
printf '# the source\naltitude (km),density (kg/m\263),temperature (K)\n0,1,288\n1,1,288\n' >"$SCRATCH/data/atmosphere/paper.csv"
bad "table not UTF-8" "paper.csv:2: invalid UTF-8: byte 0xb3 in column 28" "$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
rm "$SCRATCH/data/atmosphere/paper.csv"
mkdir "$SCRATCH/data/atmosphere/paper.csv"
bad "table a folder" "paper.csv: not a regular file (a folder)" "$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
rmdir "$SCRATCH/data/atmosphere/paper.csv"
ln -s /dev/zero "$SCRATCH/data/atmosphere/paper.csv"
bad "table a link to /dev/zero" "paper.csv: not a regular file (a character device)" \
	"$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
rm "$SCRATCH/data/atmosphere/paper.csv"
cp "$top_srcdir/data/atmosphere/paper.csv" "$SCRATCH/data/atmosphere/paper.csv"
sed 's/^1.174342105,/1.1,/' "$top_srcdir/data/aero/v2.csv" >"$SCRATCH/data/aero/v2.csv"
line=$(grep -n '^1.1,' "$SCRATCH/data/aero/v2.csv" | cut -d: -f1)
bad "drag table not increasing" "v2.csv:$line: first column 1.1 is not greater than the previous row's" \
	"$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
rm "$SCRATCH/data/aero/v2.csv"
bad "no drag table" "v2.csv: cannot open" "$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
cp "$top_srcdir/data/aero/v2.csv" "$SCRATCH/data/aero/v2.csv"
# catalog motors: propellant plus burnout within the loaded mass; a quantity twice names both lines
sed 's/^burnout_lbm = 243/burnout_lbm = 300/' "$top_srcdir/data/motors/orion-38.ini" >"$SCRATCH/data/motors/orion-38.ini"
# 1699 lbm + 300 lbm = 1999 lbm > 1966 lbm; in kg at the program's 0.453592 kg/lbm (the paper's)
bad "catalog motor heavier than loaded" "orion-38.ini: motor 'Orion 38': propellant 770.653 kg plus burnout mass 136.078 kg is 906.73 kg, more than the loaded mass 891.762 kg" \
	"$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
{ cat "$top_srcdir/data/motors/orion-38.ini"; echo 'burn_time_S = 60'; } >"$SCRATCH/data/motors/orion-38.ini"
line=$(grep -n '^burn_time_s' "$SCRATCH/data/motors/orion-38.ini" | cut -d: -f1)
bad "catalog motor key twice" "orion-38.ini:$(wc -l <"$SCRATCH/data/motors/orion-38.ini"): key 'burn_time_S' given twice in [motor] (first at line $line)" \
	"$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
{ cat "$top_srcdir/data/motors/orion-38.ini"; echo 'avg_thrust_kN = 32'; } >"$SCRATCH/data/motors/orion-38.ini"
line=$(grep -n '^avg_thrust_lbf' "$SCRATCH/data/motors/orion-38.ini" | cut -d: -f1)
bad "catalog motor quantity in two units" "motor quantity 'avg_thrust' given twice, as 'avg_thrust_kN' (first at line $line)" \
	"$APOGEE" fly --csv "$K" --data-dir "$SCRATCH/data"
rm "$SCRATCH/data/motors/orion-38.ini"
# a catalog file whose name is not UTF-8 is no motor: it is not listed among the known ones
cp "$top_srcdir/data/motors/orion-38.ini" "$SCRATCH/data/motors/orion-$(printf '\377').ini"
bad "no catalog motor" "no motor 'orion-38': $SCRATCH/data/motors/orion-38.ini does not exist" \
	"$APOGEE" motors --data-dir "$SCRATCH/data"
grep -q "$(printf '\377')" "$SCRATCH/err" && fail "a motor file name that is not UTF-8 was listed"

# --- launch options (issue 11): the [launch] keys' ranges, checked before anything loads;
# the hyphenated spellings are the same options
bad "--latitude_deg 95" "apogee: --latitude_deg 95 is outside -90..90" "$APOGEE" fly --csv "$K" --latitude_deg 95
bad "--latitude-deg -91" "apogee: --latitude_deg -91 is outside -90..90" "$APOGEE" fly --csv "$K" --latitude-deg -91
bad "--longitude_deg 400" "--longitude_deg 400 is outside -180..360" "$APOGEE" sweep --csv "$K" --longitude_deg 400
bad "--altitude-m -1" "--altitude_m -1 is outside 0..1e+09" "$APOGEE" fly --csv "$K" --altitude-m -1
bad "--mach with --speed_mps" "--speed_mps and --mach both give the launch speed: give one of them" \
	"$APOGEE" fly --csv "$K" --mach 0.8 --speed_mps 240
bad "--speed-mps with --mach" "--mach and --speed_mps both give the launch speed" \
	"$APOGEE" converge --csv "$K" --speed-mps 240 --mach 0.8
bad "--mach -0.5" "--mach -0.5 is outside 0..300" "$APOGEE" fly --csv "$K" --mach -0.5
bad "--flight_path_angle_deg 91" "--flight_path_angle_deg 91 is outside -90..90" \
	"$APOGEE" fly --csv "$K" --flight_path_angle_deg 91
bad "--heading_deg abc" "--heading_deg: 'abc' is not a finite number" "$APOGEE" fly --csv "$K" --heading_deg abc
bad "--heading-deg 361" "--heading_deg 361 is outside 0..360" "$APOGEE" fly --csv "$K" --heading-deg 361
bad "--ignition_delay_s -5" "--ignition_delay_s -5 is outside 0..3.2e+07" "$APOGEE" fly --csv "$K" --ignition_delay_s -5
bad "--ignition-delay-s nan" "--ignition_delay_s: 'nan' is not a finite number" \
	"$APOGEE" fly --csv "$K" --ignition-delay-s nan
bad "launch option's hint" "Try 'apogee fly --help'" "$APOGEE" fly --csv "$K" --latitude_deg 95
bad "--wind no file" "$SCRATCH/none.csv: cannot open" "$APOGEE" fly --csv "$K" --wind "$SCRATCH/none.csv"
bad "--wind name not in the data folder" "wind/calm.csv: cannot open" "$APOGEE" fly --csv "$K" --wind calm
printf '# km, not m\naltitude (km),east (m/s),north (m/s)\n0,1,1\n' >"$SCRATCH/wind-km.csv"
bad "--wind in km" "wind-km.csv:2: the header is 'altitude (km),east (m/s),north (m/s)'; expected 3 columns in the units (m), (m/s), (m/s)" \
	"$APOGEE" fly --csv "$K" --wind "$SCRATCH/wind-km.csv"
expect 0 "" "$APOGEE" fly --latitude-deg 28.5 --longitude_deg 279.5 --mach 0.82 --wind "$FIX/wind-shear.csv"
expect 0 "" "$APOGEE" fly --help
out_has "--latitude_deg D"
out_has "--wind FILE"

# --- the vehicle file's [launch], [planet], [body] and steering: file, line and value
printf '[vehicle]\npayload_kg = 3000\n[launch]\nlatitude_deg = 95\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/lat.ini"
bad "[launch] latitude 95" "lat.ini:4: latitude_deg 95 is outside -90..90" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/lat.ini"
printf '[vehicle]\npayload_kg = 3000\n[launch]\nlattitude_deg = 9\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/lat2.ini"
bad "[launch] unknown key" "lat2.ini:4: unknown key 'lattitude_deg' in [launch] (expected latitude_deg, longitude_deg," \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/lat2.ini"
printf '[vehicle]\npayload_kg = 3000\n[launch]\nmach = 0.8\nspeed_mps = 240\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/speed.ini"
bad "[launch] mach and speed_mps" "speed.ini:5: speed_mps and mach (line 4) both give the launch speed" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/speed.ini"
printf '[vehicle]\npayload_kg = 3000\n[planet]\nradius_m = -6e6\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/planet.ini"
bad "[planet] radius" "planet.ini:4: radius_m -6e6 is not positive" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/planet.ini"
printf '[body]\nmass_kg = 10\nreference_area_m2 = 0.1\ncd = 0.5\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/body.ini"
bad "[body] with stages" "body.ini:6: a file describes stages or a [body], not both" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/body.ini"
printf '[body]\nmass_kg = 10\nreference_area_m2 = 0.1\ncd = -1\n' >"$SCRATCH/body-cd.ini"
bad "[body] cd negative" "body-cd.ini:4: cd -1 is below 0" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/body-cd.ini"
printf '[vehicle]\npayload_kg = 3000\n[stage 1]\nmotor = orion-38\nsteering = fixed\nelevation_deg = 5\npitch_kick_deg = 2\n' >"$SCRATCH/steer.ini"
bad "a steering key of another steering" "steer.ini:7: [stage 1]: 'pitch_kick_deg' is a key of steering = gravity_turn, not of steering = fixed (its keys: elevation_deg, azimuth_deg)" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/steer.ini"
printf '[vehicle]\npayload_kg = 3000\n[stage 1]\nmotor = orion-38\nsteering = pitch_program\npitch_program = ./none.csv\n' >"$SCRATCH/prog.ini"
bad "no pitch program" "prog.ini:6: [stage 1] pitch_program: $SCRATCH/./none.csv: cannot open" \
	"$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/prog.ini"
printf '[vehicle]\npayload_kg = 3000\nwind = ./none.csv\n[stage 1]\nmotor = orion-38\n' >"$SCRATCH/wind.ini"
bad "the vehicle's wind table missing" "$SCRATCH/./none.csv: cannot open" "$APOGEE" fly --csv "$K" --vehicle "$SCRATCH/wind.ini"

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

echo "$kinds kinds of bad input checked"
[ "$kinds" -ge 60 ] || fail "only $kinds kinds of bad input (the suite promises at least 60)"
finish
