#!/bin/sh
# report-check.sh: the report's manifest and `apogee report --check DIR`. A report made
# from a copy of the paper's vehicle beside a small definition (so the test can edit it):
# its manifest's hashes are coreutils' sha256sum of the files (an independent
# implementation), SOURCE_DATE_EPOCH is recorded; --check passes on the untouched report
# (without SOURCE_DATE_EPOCH in its own environment: it must take the recorded one), does
# not modify it and leaves no temporary folder; after an edit of the vehicle copy's
# payload it exits 3 and names that file with its old and new hashes; misuse exits 2; two
# runs still give the same bytes.
. "${top_srcdir:-.}/tests/lib.sh"

for tool in python3 sha256sum; do
	command -v "$tool" >/dev/null || { echo "$tool is needed"; exit 99; }
done
unset DISPLAY WAYLAND_DISPLAY SOURCE_DATE_EPOCH

IN="$SCRATCH/in"
OUT="$SCRATCH/report"
mkdir -p "$IN" "$SCRATCH/tmp"
cp "$top_srcdir/data/vehicles/pegasus-xl.ini" "$IN/my-vehicle.ini"
cat >"$IN/check.ini" <<'EOF'
[report]
name = check
title = The manifest's check
vehicle = my-vehicle.ini
dt_s = 0.05
trace_interval_s = 1
reference = paper

[convergence]
dt_s = 0.2, 0.1
EOF

# sha256sum's hash of a file
sha() { sha256sum "$1" | cut -d' ' -f1; }

# manifest_get EXPR: a Python expression over the manifest 'm' of $OUT, printed
manifest_get() {
	python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['manifest']; print($1)" "$OUT/data/summary.json"
}

# the input of role $1 whose path ends in $2: its recorded path and sha256
input_of() {
	python3 - "$OUT/data/summary.json" "$1" "$2" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["manifest"]
hits = [i for i in m["inputs"] if i["role"] == sys.argv[2] and i["path"].endswith(sys.argv[3])]
print(" ".join([hits[0]["path"], hits[0]["sha256"]]) if len(hits) == 1 else "none")
PY
}

SOURCE_DATE_EPOCH=1700000000 expect 0 "" "$APOGEE" report "$IN/check.ini" -o "$OUT" --quiet

# --- the manifest: coreutils' hashes of the files read, the epoch, the command
set -- $(input_of definition check.ini)
[ "${2:-}" = "$(sha "$IN/check.ini")" ] || fail "the definition's sha256 '${2:-}' is not sha256sum's $(sha "$IN/check.ini")"
set -- $(input_of vehicle my-vehicle.ini)
VPATH_REC=$1
[ "${2:-}" = "$(sha "$IN/my-vehicle.ini")" ] || fail "the vehicle's sha256 '${2:-}' is not sha256sum's"
for m in orion-50s-xl orion-50-xl orion-38; do
	set -- $(input_of motor "motors/$m.ini")
	[ "${2:-}" = "$(sha "$top_srcdir/data/motors/$m.ini")" ] || fail "motor $m: '${2:-}' is not sha256sum's"
done
for t in report.html report.css; do
	set -- $(input_of template "templates/$t")
	[ "${2:-}" = "$(sha "$top_srcdir/templates/$t")" ] || fail "template $t: '${2:-}' is not sha256sum's"
done
set -- $(input_of cd_table aero/v2.csv)
[ "${2:-}" = "$(sha "$top_srcdir/data/aero/v2.csv")" ] || fail "the Cd table's sha256 is not sha256sum's"
set -- $(input_of atmosphere atmosphere/paper.csv)
[ "${2:-}" = "$(sha "$top_srcdir/data/atmosphere/paper.csv")" ] || fail "the atmosphere's sha256 is not sha256sum's"
[ "$(manifest_get "m['source_date_epoch']")" = 1700000000 ] || fail "SOURCE_DATE_EPOCH was not recorded"
[ "$(manifest_get "m['solver']['method'], m['solver']['dt_s']")" = "euler 0.05" ] ||
	fail "the solver: $(manifest_get "m['solver']")"
[ "$(manifest_get "' '.join(m['command'])")" = "apogee report $IN/check.ini -o $OUT" ] ||
	fail "the command: $(manifest_get "m['command']")"
[ "$(manifest_get "m['seed']")" = None ] || fail "a seed without a dispersion: $(manifest_get "m['seed']")"
grep -qF "$(sha "$IN/my-vehicle.ini" | cut -c1-16)" "$OUT/index.html" || fail "index.html does not list the vehicle's hash"

# --- two runs give the same bytes (the manifest included)
cp -R "$OUT" "$SCRATCH/before"
SOURCE_DATE_EPOCH=1700000000 expect 0 "" "$APOGEE" report "$IN/check.ini" -o "$OUT" --quiet
diff -r "$SCRATCH/before" "$OUT" >/dev/null || fail "a rerun into the same folder differs"

# --- --check on the untouched report: identical, DIR untouched, no temporary folder left
TMPDIR="$SCRATCH/tmp" expect 0 "" "$APOGEE" report --check "$OUT"
out_has "byte-identical to its rerun"
diff -r "$SCRATCH/before" "$OUT" >/dev/null || fail "--check modified the report"
[ -z "$(ls -A "$SCRATCH/tmp")" ] || fail "--check left $(ls -A "$SCRATCH/tmp") in TMPDIR"

# --- without the recorded epoch the rerun's PDF dates differ: --check must use it
SOURCE_DATE_EPOCH=1800000000 TMPDIR="$SCRATCH/tmp" expect 0 "" "$APOGEE" report --check "$OUT"

# --- an edited vehicle: exit 3, the file named with its old and new hashes
OLD=$(sha "$IN/my-vehicle.ini")
sed 's/^payload_kg = 3000$/payload_kg = 2500/' "$IN/my-vehicle.ini" >"$IN/v.tmp" && mv "$IN/v.tmp" "$IN/my-vehicle.ini"
NEW=$(sha "$IN/my-vehicle.ini")
[ "$OLD" != "$NEW" ] || fail "the edit did not change the vehicle file"
TMPDIR="$SCRATCH/tmp" expect 3 "" "$APOGEE" report --check "$OUT"
out_has "vehicle $VPATH_REC changed (sha256 $OLD -> $NEW)"
out_has "differs: data/summary.json"
out_has "differs: data/trajectory.csv"
grep -qF "definition" "$SCRATCH/out" && fail "an unchanged definition is named: $(cat "$SCRATCH/out")"
diff -r "$SCRATCH/before" "$OUT" >/dev/null || fail "--check modified the report after the edit"
[ -z "$(ls -A "$SCRATCH/tmp")" ] || fail "--check left $(ls -A "$SCRATCH/tmp") in TMPDIR (exit 3)"

# --- a manifest edited to name an output (--junit FILE): the rerun writes its temporary
# folder alone, never a file the report's own text names
cp -R "$OUT" "$SCRATCH/edited"
python3 - "$SCRATCH/edited/data/summary.json" "$SCRATCH/victim.xml" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["manifest"]["command"] += ["--junit", sys.argv[2]]
json.dump(doc, open(sys.argv[1], "w"))
PY
echo precious >"$SCRATCH/victim.xml"
TMPDIR="$SCRATCH/tmp" expect 3 "" "$APOGEE" report --check "$SCRATCH/edited"
[ "$(cat "$SCRATCH/victim.xml")" = precious ] || fail "--check wrote the --junit file its manifest named"

# --- misuse and failures
expect 2 "takes no definition, -o or model options" "$APOGEE" report --check "$OUT" -o "$SCRATCH/x"
expect 2 "summary.json" "$APOGEE" report --check "$SCRATCH/no-such-report"
mkdir -p "$SCRATCH/bad/data"
echo '{"apogee_m": 1}' >"$SCRATCH/bad/data/summary.json"
expect 2 "no manifest.command" "$APOGEE" report --check "$SCRATCH/bad"
rm -f "$IN/check.ini"
TMPDIR="$SCRATCH/tmp" expect 2 "the rerun of" "$APOGEE" report --check "$OUT"
[ -z "$(ls -A "$SCRATCH/tmp")" ] || fail "a failed --check left $(ls -A "$SCRATCH/tmp") in TMPDIR"
"$APOGEE" report --help | grep -q -- "--check DIR" || fail "report --help does not describe --check"

finish
