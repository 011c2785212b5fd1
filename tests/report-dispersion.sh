#!/bin/sh
# report-dispersion.sh: a report definition's [dispersion] (tests/fixtures/report-disp-small.ini,
# 200 samples): the Dispersion section of index.html (and its entry in the contents) and of
# report.pdf, its figures and its dispersion/ folder; the report byte for byte the same on
# 1 and 2 threads; summary.json's P50 and mean against a type 7 median and a mean computed
# here from samples.jsonl; bad [dispersion] input names the file and line.
. "${top_srcdir:-.}/tests/lib.sh"

for tool in python3 pdftotext; do
	command -v "$tool" >/dev/null || { echo "$tool is needed (./bootstrap installs it)"; exit 99; }
done
unset DISPLAY WAYLAND_DISPLAY SOURCE_DATE_EPOCH

# both into one folder (the page names it in its command), each moved aside after
A="$SCRATCH/one" B="$SCRATCH/two"
expect 0 "" "$APOGEE" report "$FIX/report-disp-small.ini" -o "$SCRATCH/r" --threads 1 --quiet
mv "$SCRATCH/r" "$A"
expect 0 "" "$APOGEE" report "$FIX/report-disp-small.ini" -o "$SCRATCH/r" --threads 2 --quiet
mv "$SCRATCH/r" "$B"
for f in index.html report.pdf dispersion/samples.jsonl dispersion/summary.json dispersion/sensitivity.json \
	dispersion/figures/disp-histogram.png dispersion/figures/disp-histogram-narrow.png \
	dispersion/figures/disp-boxes.png dispersion/figures/disp-scatter.png \
	dispersion/figures/disp-convergence.png dispersion/figures/disp-tornado.png; do
	[ -s "$A/$f" ] || fail "$f is missing"
done
# the same report whatever the threads: every file, byte for byte
( cd "$A" && find . -type f | sort ) >"$SCRATCH/files-a"
( cd "$B" && find . -type f | sort ) >"$SCRATCH/files-b"
cmp -s "$SCRATCH/files-a" "$SCRATCH/files-b" || fail "the two reports hold different files"
while read -r f; do
	cmp -s "$A/$f" "$B/$f" || fail "$f differs between --threads 1 and --threads 2"
done <"$SCRATCH/files-a"

# the section, its entry in the contents, its tables and figures
grep -q '<li><a href="#dispersion">Dispersion</a></li>' "$A/index.html" || fail "no Dispersion in the contents"
grep -q '<section id="dispersion">' "$A/index.html" || fail "no Dispersion section"
python3 - "$A/index.html" <<'PY' || fail "the Dispersion section's order, tables or figures"
import re, sys
s = open(sys.argv[1], encoding="utf-8").read()
v, d, f = s.find('<section id="verification">'), s.find('<section id="dispersion">'), s.find('<section id="figures">')
sec = s[d:f]
ok = d > 0 and f > d and (v < 0 or v < d)
for needle in ("200 Monte Carlo samples", "seed 20261214", "Apogee (km)", "P5 95 % interval", "Wilks",
               "Thresholds", "Clopper", "Sensitivities", "SRC, apogee",
               'src="dispersion/figures/disp-histogram.png"', 'srcset="dispersion/figures/disp-tornado-narrow.png"',
               "Figure D1.", "Figure D5.", "200 samples, seed 20261214."):
    if needle not in sec:
        print("the section lacks", repr(needle)); ok = False
if sec.count("<figure ") != 5:
    print("figures in the section:", sec.count("<figure ")); ok = False
sys.exit(0 if ok else 1)
PY
pdftotext -layout "$A/report.pdf" "$SCRATCH/pdf.txt" || fail "pdftotext"
for needle in "Dispersion" "P50 95 % interval" "Sensitivities" "Figure D1." "Figure D5."; do
	grep -qF -- "$needle" "$SCRATCH/pdf.txt" || fail "report.pdf lacks '$needle'"
done

# summary.json against samples.jsonl: the median (type 7) and the mean of the apogees
python3 - "$A/dispersion/samples.jsonl" "$A/dispersion/summary.json" <<'PY' || fail "summary.json's P50 or mean"
import json, math, sys
x = sorted(json.loads(l)["outputs"]["apogee_m"] for l in open(sys.argv[1]) if '"outputs"' in l)
s = json.load(open(sys.argv[2]))
o = s["outputs"]["apogee_m"]
h = (len(x) - 1) * 0.5
lo = math.floor(h)
p50 = x[lo] + (h - lo) * (x[lo + 1] - x[lo])
mean = sum(x) / len(x)
ok = len(x) == 200 and s["samples"] == 200
ok = ok and abs(o["percentiles"]["p50"]["value"] - p50) <= 1e-9 * p50
ok = ok and abs(o["mean"] - mean) <= 1e-9 * mean
print(len(x), o["percentiles"]["p50"]["value"], p50, o["mean"], mean)
sys.exit(0 if ok else 1)
PY

# a factor where a _scale's deviation belongs: the report is made, with a warning naming
# the line and the factors (1 + 0.9, 1 + 1.1)
sed 's/^cd_scale = .*/cd_scale = uniform 0.9 1.1/' "$FIX/report-disp-small.ini" >"$SCRATCH/factor.ini"
expect 0 "factor.ini:15: warning: cd_scale = uniform 0.9 1.1 draws factors 1.9 to 2.1" \
	"$APOGEE" report "$SCRATCH/factor.ini" -o "$SCRATCH/factor" --threads 2
[ -s "$SCRATCH/factor/index.html" ] || fail "the warned report was not made"

# bad [dispersion] input: the file and line
expect 2 "apogee: $FIX/report-disp-bad.ini:8: cd_scale: distribution 'normal -0.1'" "$APOGEE" report "$FIX/report-disp-bad.ini" -o "$SCRATCH/bad" --quiet
expect 2 "apogee: $FIX/report-disp-bad-input.ini:7: input 'stage4.thrust_scale'" "$APOGEE" report "$FIX/report-disp-bad-input.ini" -o "$SCRATCH/bad" --quiet
[ -e "$SCRATCH/bad" ] && fail "a failed report left $SCRATCH/bad"
# a report without [dispersion] has no section and no dispersion/ folder
expect 0 "" "$APOGEE" report "$FIX/custom-report.ini" -o "$SCRATCH/plain" --quiet
grep -qi 'id="dispersion"\|Monte Carlo' "$SCRATCH/plain/index.html" && fail "custom-report.ini: a Dispersion section without [dispersion]"
[ -e "$SCRATCH/plain/dispersion" ] && fail "custom-report.ini: a dispersion/ folder without [dispersion]"
finish
