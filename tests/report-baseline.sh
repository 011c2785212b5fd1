#!/bin/sh
# report-baseline.sh: `apogee report --baseline DIR` and `apogee diff OLD NEW` on a
# payload change. The baseline is the paper's report (payload 3000 kg); the new run flies
# 2900 kg. Expected: payload_kg changes by -100 kg (-100/3000 = -3.33 %); the lighter
# vehicle climbs higher, so apogee_m increases, by exactly the difference of the two
# summary.json apogees (read from the files here, in python3); a tolerance on apogee_m
# passes or fails as that relative change says; the report gains the section and the
# overlay figures. Two identical reports: "no changes", exit 0.
. "${top_srcdir:-.}/tests/lib.sh"

for tool in python3 tidy pdftotext; do
	command -v "$tool" >/dev/null || { echo "$tool is needed (./bootstrap installs it)"; exit 99; }
done
unset DISPLAY WAYLAND_DISPLAY SOURCE_DATE_EPOCH

BASE="$SCRATCH/base" NEW="$SCRATCH/new"
# --yes: on a loaded machine the pilot flight's estimate may pass three minutes and ask
expect 0 "" "$APOGEE" report -o "$BASE" --quiet --yes
expect 0 "" "$APOGEE" report --payload 2900 --baseline "$BASE" -o "$NEW" --quiet --yes

# the two summaries, as python3 reads them
py() {
	python3 -c "import json,sys
old=json.load(open(sys.argv[1])); new=json.load(open(sys.argv[2]))
$1" "$BASE/data/summary.json" "$NEW/data/summary.json"
}
py "sys.exit(0 if old['payload_kg'] == 3000 and new['payload_kg'] == 2900 else 1)" || fail "the payloads"
py "sys.exit(0 if new['apogee_m'] > old['apogee_m'] else 1)" || fail "a lighter payload flies no higher"
# the new report read the baseline's two files: its manifest lists them, hashed (hashlib's SHA-256 here)
python3 - "$NEW/data/summary.json" "$BASE" <<'PY' || fail "the manifest does not list the baseline's files with their SHA-256"
import hashlib, json, os, sys
j = json.load(open(sys.argv[1]))
got = {os.path.basename(x["path"]): x["sha256"] for x in j["manifest"]["inputs"] if x["role"] == "baseline"}
want = {f: hashlib.sha256(open(os.path.join(sys.argv[2], "data", f), "rb").read()).hexdigest()
        for f in ("summary.json", "trajectory.csv")}
assert got == want, (got, want)
PY

# --- apogee diff ------------------------------------------------------------------------
expect 3 "" "$APOGEE" diff "$BASE" "$NEW" --json
cp "$SCRATCH/out" "$SCRATCH/diff.json"
python3 - "$SCRATCH/diff.json" "$BASE/data/summary.json" "$NEW/data/summary.json" <<'PY' || fail "diff --json: the payload and apogee entries"
import json, sys
d = json.load(open(sys.argv[1])); old = json.load(open(sys.argv[2])); new = json.load(open(sys.argv[3]))
e = {x["key"]: x for x in d["entries"]}
p = e["payload_kg"]
assert p["old"] == 3000 and p["new"] == 2900 and p["abs"] == -100, p
assert abs(p["rel"] - (-100 / 3000)) < 1e-15, p
a = e["apogee_m"]
assert a["abs"] > 0, a
assert a["abs"] == new["apogee_m"] - old["apogee_m"], (a["abs"], new["apogee_m"] - old["apogee_m"])
assert abs(a["rel"] - (new["apogee_m"] - old["apogee_m"]) / old["apogee_m"]) < 1e-15, a
# exact by default: every change counts; the keys in the summary's order
assert d["past_tolerance"] == d["changes"] == len(d["entries"]) > 2, d["changes"]
keys = [x["key"] for x in d["entries"]]
assert keys.index("payload_kg") < keys.index("apogee_m") < keys.index("burnout[2].t_s") if "burnout[2].t_s" in keys \
	else keys.index("payload_kg") < keys.index("apogee_m"), keys
assert all(x["past_tolerance"] and x["tolerance"] is None for x in d["entries"])
PY
# the text form: payload_kg's row with its change
expect 3 "" "$APOGEE" diff "$BASE" "$NEW"
grep -E '^PAST +payload_kg +3000 +2900 +-100 +-3.333 % +exact$' "$SCRATCH/out" >/dev/null ||
	fail "diff: no payload_kg row: $(grep payload_kg "$SCRATCH/out")"
out_has "past tolerance"
# Markdown
expect 3 "" "$APOGEE" diff "$BASE/data/summary.json" "$NEW" --markdown
out_has '| **PAST** | `payload_kg` | 3000 | 2900 | -100 | -3.333 % | exact |'

# a tolerance on apogee_m alone (every other key ignored): the relative change r, in %,
# rounded up passes and rounded down fails
r=$(py "print((new['apogee_m'] - old['apogee_m']) / old['apogee_m'] * 100)")
up=$(python3 -c "import math; print(math.ceil($r * 1000) / 1000)")
down=$(python3 -c "import math; print(math.floor($r * 1000) / 1000)")
dm=$(py "print(new['apogee_m'] - old['apogee_m'])")
expect 0 "" "$APOGEE" diff "$BASE" "$NEW" --ignore '*' --tol "apogee_m=$up%"
out_has "1 change, 0 past tolerance (1 value compared)"
expect 3 "" "$APOGEE" diff "$BASE" "$NEW" --ignore '*' --tol "apogee_m=$down%"
out_has "1 change, 1 past tolerance"
expect 3 "" "$APOGEE" diff "$BASE" "$NEW" --ignore '*' --tol "apogee_m=1%"
expect 0 "" "$APOGEE" diff "$BASE" "$NEW" --ignore '*' --tol "apogee_m=$dm"
# a default of 100 % covers every number that was not 0 (stage 3's delta-v grows 69 %); the
# validity ledger's spans are a list whose entries shift (the lighter rocket dips below the
# Cd table's last Mach once more: a span more), so it is left out
expect 0 "" "$APOGEE" diff "$BASE" "$NEW" --tol '100%' --ignore 'final.*' --ignore '*pressure_loss_mps' \
	--ignore 'validity*'
# identical reports
expect 0 "" "$APOGEE" diff "$BASE" "$BASE"
out_has "no changes"
expect 0 "" "$APOGEE" diff "$NEW" "$NEW/data/summary.json" --markdown
out_has "**No changes**"

# misuse and unreadable files
expect 2 "missing NEW" "$APOGEE" diff "$BASE"
expect 2 "unexpected argument 'x'" "$APOGEE" diff "$BASE" "$NEW" x
expect 2 "'5x' is not a tolerance" "$APOGEE" diff "$BASE" "$NEW" --tol apogee_m=5x
expect 2 "not a report folder" "$APOGEE" diff "$SCRATCH" "$NEW"
expect 1 "$SCRATCH/nothing.json" "$APOGEE" diff "$SCRATCH/nothing.json" "$NEW"
printf '{\n  "apogee_m": 1,\n  "t_s": ,\n}\n' >"$SCRATCH/bad.json"
expect 1 "$SCRATCH/bad.json:3:" "$APOGEE" diff "$SCRATCH/bad.json" "$NEW"
expect 0 "" "$APOGEE" diff --help
out_has "Without --tol the comparison is exact"

# --- the report's section -----------------------------------------------------------------
for f in figures/baseline-trajectory.png figures/baseline-trajectory-narrow.png figures/baseline-speed.png \
	figures/baseline-speed-narrow.png index.html report.pdf; do
	[ -s "$NEW/$f" ] || fail "$f is missing"
done
# a vertical flight has no downrange path to overlay
[ -e "$NEW/figures/baseline-path.png" ] && fail "a path overlay for a vertical flight"
tidy -e -q "$NEW/index.html" >"$SCRATCH/tidy" 2>&1 || fail "tidy: $(cat "$SCRATCH/tidy")"
python3 - "$NEW/index.html" >"$SCRATCH/page.txt" <<'PY'
import html, re, sys
s = open(sys.argv[1], encoding="utf-8").read()
s = re.sub(r"<(tr|p|figcaption|h[1-6]|li|summary)([ >])", "\n<\\1\\2", s)
s = html.unescape(re.sub(r"<[^>]+>", " ", s))
print(re.sub(r"[ \t]+", " ", s))
PY
page_has() {
	grep -qF -- "$1" "$SCRATCH/page.txt" || fail "the page lacks '$1'"
}
page_has "Changes since the baseline"
n=$(python3 -c "import json; print(json.load(open('$SCRATCH/diff.json'))['changes'])")
total=$(python3 -c "import json; print(json.load(open('$SCRATCH/diff.json'))['compared'])")
page_has "Compared with the baseline report in $BASE (its data/summary.json), $n of the $total values changed"
page_has "payload_kg kg 3000.0 2900.0 -100.0 -3.33 %"
# apogee_m in km as the report prints it, from the summaries
row=$(py "a, b = old['apogee_m'] / 1000, new['apogee_m'] / 1000
print('apogee_m km %.3f %.3f %+.3f %+.2f %%' % (a, b, b - a, (b - a) / a * 100))")
page_has "$row"
page_has "Figure 11. Changes since the baseline: altitude against time."
page_has "Figure 12. Changes since the baseline: vertical velocity against time."
page_has "grey, from $BASE/data/trajectory.csv"
grep -q 'href="#fig-baseline-trajectory">Figure 11</a> (altitude against time) and <a href="#fig-baseline-speed">Figure 12</a>' \
	"$NEW/index.html" || fail "the section's links to its figures"
# the section sits after the flight data and before the sweeps
python3 - "$NEW/index.html" <<'PY' || fail "the section's place in the page"
import sys
s = open(sys.argv[1], encoding="utf-8").read()
assert s.index('id="flight"') < s.index('id="baseline"') < s.index('id="sweeps"')
PY
# the PDF: the section's text and its figure pages
pdftotext -layout "$NEW/report.pdf" "$SCRATCH/report.txt"
for s in "Changes since the baseline" "The flight" "The studies" "Figure 11. Changes since the baseline: altitude against time"; do
	grep -qF -- "$s" "$SCRATCH/report.txt" || fail "report.pdf lacks '$s'"
done
grep -E 'payload_kg +kg +3000\.0 +2900\.0 +-100\.0 +-3\.33 %' "$SCRATCH/report.txt" >/dev/null ||
	fail "report.pdf: no payload_kg row"
# the report without --baseline has no such section or figures
grep -q 'id="baseline"' "$BASE/index.html" && fail "a baseline section without --baseline"
[ -e "$BASE/figures/baseline-trajectory.png" ] && fail "baseline figures without --baseline"

# a baseline equal to the run: nothing changed
expect 0 "" "$APOGEE" report --baseline "$BASE" -o "$SCRATCH/same" --quiet --yes
expect 0 "" "$APOGEE" diff "$BASE" "$BASE" --json
total=$(printf '%s' "$(cat "$SCRATCH/out")" | python3 -c "import json, sys; print(json.load(sys.stdin)['compared'])")
grep -q "none of the $total values changed" "$SCRATCH/same/index.html" || fail "a report equal to its baseline"

# a bad baseline: an error naming it, nothing written
expect 2 "--baseline $SCRATCH/none: No such file or directory" "$APOGEE" report --baseline "$SCRATCH/none" \
	-o "$SCRATCH/bad1" --quiet --yes
[ -e "$SCRATCH/bad1" ] && fail "a report written with a missing baseline"
expect 2 "not a report folder (it holds no data/summary.json)" "$APOGEE" report --baseline "$SCRATCH" \
	-o "$SCRATCH/bad2" --quiet --yes
[ -e "$SCRATCH/bad2" ] && fail "a report written with a baseline that is not a report"
mkdir -p "$SCRATCH/broken/data"
cp "$BASE/data/trajectory.csv" "$SCRATCH/broken/data/"
printf '{\n  "apogee_m": 1,\n  "x": tru\n}\n' >"$SCRATCH/broken/data/summary.json"
expect 1 "$SCRATCH/broken/data/summary.json:3:" "$APOGEE" report --baseline "$SCRATCH/broken" \
	-o "$SCRATCH/bad3" --quiet --yes
[ -e "$SCRATCH/bad3" ] && fail "a report written with a broken baseline"
finish
