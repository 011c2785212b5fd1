#!/bin/sh
# report.sh: `apogee report` end to end, without a display: every file and figure is
# there, the HTML is well-formed and escapes what it inserts, the PDFs have their pages
# and metadata, reruns are byte-identical, and a failed or killed run leaves the previous
# report as it was.
. "${top_srcdir:-.}/tests/lib.sh"

for tool in python3 tidy pdfinfo; do
	command -v "$tool" >/dev/null || { echo "$tool is needed (./bootstrap installs it)"; exit 99; }
done
unset DISPLAY WAYLAND_DISPLAY
unset SOURCE_DATE_EPOCH

OUT="$SCRATCH/paper"
expect 0 "wrote $OUT/ (index.html, " "$APOGEE" report -o "$OUT" --format png,pdf,svg

# --- the files
for f in index.html report.css report.pdf data/summary.json data/trajectory.csv data/atmosphere.csv data/sweep.csv \
	data/convergence.csv data/stage-sweep-1.csv data/stage-sweep-2.csv data/stage-sweep-3.csv; do
	[ -s "$OUT/$f" ] || fail "$f is missing or empty"
done
# the report's atmosphere is apogee atmosphere's: the paper's table every kilometre
"$APOGEE" atmosphere --alt 0:1146000:1000 --csv "$SCRATCH/atmos.csv" || fail "apogee atmosphere --csv failed"
cmp -s "$OUT/data/atmosphere.csv" "$SCRATCH/atmos.csv" ||
	fail "data/atmosphere.csv differs from apogee atmosphere --alt 0:1146000:1000"
[ "$(sed -n 2p "$OUT/data/atmosphere.csv" | cut -d, -f4)" = 1.225 ] ||
	fail "data/atmosphere.csv: sea-level density is not the paper table's 1.225 kg/m^3"
for fig in convergence trajectory speed acceleration mach-altitude mass sweep stage-sweeps atmosphere thrust; do
	for ext in png pdf svg; do
		[ -s "$OUT/figures/$fig.$ext" ] || fail "figures/$fig.$ext is missing"
	done
done
for fig in convergence trajectory speed acceleration mach-altitude mass sweep stage-sweeps atmosphere thrust; do
	[ -s "$OUT/figures/$fig-narrow.png" ] || fail "figures/$fig-narrow.png (the phone-sized variant) is missing"
	grep -qF "<source media=\"(max-width: 40rem)\" srcset=\"figures/$fig-narrow.png\">" "$OUT/index.html" ||
		fail "index.html does not offer figures/$fig-narrow.png to narrow screens"
done
# the flight table carries the design loads, ascent and descent apart, each in the unit that
# fits (the paper's run: about 100 kPa on the ascent, MPa at the impact)
for s in "Maximum dynamic pressure, ascent" "kPa at 39." "Maximum dynamic pressure, descent" "MPa at 1198." \
	"Maximum acceleration, ascent" "g₀ at 69.10 s"; do
	grep -qF "$s" "$OUT/index.html" || fail "the flight table lacks '$s'"
done
ls -a "$SCRATCH" | grep -q '\.tmp-' && fail "a temporary folder was left behind"

# --- the page: every <img src> exists, every figure has alt text and a caption
# the comparison with the paper: a row's difference and its relative difference agree in
# being zero or not (a difference printed 0.000 beside -0.02 % read as a contradiction),
# and the difference is ours minus the paper's, as printed, to the difference's digits
python3 - "$OUT/index.html" <<'PY' || fail "the comparison table's differences"
import re, sys
page = open(sys.argv[1], encoding="utf-8").read()
table = page[page.index("<h2>Comparison with"):]
table = table[:table.index("</table>")]
rows = re.findall(r"<tr><td>([^<]*)</td><td class=\"num\">([^<]*)</td><td class=\"num\">([^<]*)</td>"
                  r"<td class=\"num\">([^<]*)</td><td class=\"num\">([^<]*) %</td>", table)
assert len(rows) >= 10, rows
for name, paper, ours, diff, rel in rows:
    d, r = float(diff), float(rel)
    assert (d == 0) == (r == 0), (name, diff, rel)
    digits = len(diff.split(".")[1]) if "." in diff else 0
    # ours is printed to fewer digits than the difference: it agrees to the coarser of the two
    tol = 0.5 * 10 ** -min(digits, len(ours.split(".")[1]) if "." in ours else 0) + 1e-12
    assert abs(float(ours) - float(paper) - d) <= tol, (name, paper, ours, diff)
PY

python3 - "$OUT" <<'PY' || fail "index.html images, alt text or captions"
import html.parser, os, sys
out = sys.argv[1]
class P(html.parser.HTMLParser):
    def __init__(s):
        super().__init__(); s.imgs = []; s.caps = 0; s.links = []
    def handle_starttag(s, tag, a):
        a = dict(a)
        if tag == "img": s.imgs.append(a)
        if tag == "figcaption": s.caps += 1
        if tag == "a" and "href" in a: s.links.append(a["href"])
p = P(); p.feed(open(os.path.join(out, "index.html"), encoding="utf-8").read())
ok = len(p.imgs) == 10 and p.caps == 10
for i in p.imgs:
    ok &= os.path.isfile(os.path.join(out, i["src"])) and len(i.get("alt", "").strip()) > 20
for h in p.links:
    if not h.startswith("#") and not h.startswith("http"):
        ok &= os.path.isfile(os.path.join(out, h))
sys.exit(0 if ok else 1)
PY
tidy -e -q "$OUT/index.html" >"$SCRATCH/tidy" 2>&1 || fail "tidy: $(cat "$SCRATCH/tidy")"
grep -q 'http[s]*://' "$OUT/index.html" && fail "index.html refers to the network"
grep -q '<script' "$OUT/index.html" && fail "index.html has a script"
grep -qF "Comparison with the paper" "$OUT/index.html" || fail "no comparison with the paper"
grep -qF "1145.138" "$OUT/index.html" || fail "the apogee is not in the page"
grep -qF 'id="verification"' "$OUT/index.html" || fail "no verification section"
grep -qF "U.S. Standard Atmosphere 1976" "$OUT/index.html" || fail "no atmosphere comparison"
# the thrust figure says what the paper's run flew: each stage's constant catalog thrust
# (Orion 50S XL: 140802 lbf = 626.3 kN; its specific impulse 9,737,000 / 33,121 = 294.0 s)
grep -qF 'id="fig-thrust"' "$OUT/index.html" || fail "no thrust figure"
grep -qF "stage 1 (Orion 50S XL): constant thrust (the paper&#39;s model), 626.3 kN average" "$OUT/index.html" ||
	grep -qF "stage 1 (Orion 50S XL): constant thrust (the paper's model), 626.3 kN average" "$OUT/index.html" ||
	fail "the thrust figure does not say the paper's run flew constant thrust"
grep -qF "specific impulse 294.0 s" "$OUT/index.html" || fail "the thrust figure lacks stage 1's specific impulse"
grep -qF "no back-pressure term" "$OUT/index.html" || fail "the paper's report does not say there is no back-pressure"
grep -qF "Pressure loss" "$OUT/index.html" && fail "the paper's report shows a pressure-loss column (no exit area)"

# --- the PDFs
pdfinfo "$OUT/report.pdf" >"$SCRATCH/info" || fail "pdfinfo report.pdf"
# the inputs and tables (at least two pages: page 1 is the inputs and flight data), then
# the ten figures, one page each
pages=$(sed -n 's/^Pages: *//p' "$SCRATCH/info")
[ "${pages:-0}" -ge 12 ] || fail "report.pdf should have at least 12 pages: $pages"
grep -q "^Title: *Pegasus XL sounding rocket: the paper's studies" "$SCRATCH/info" || fail "report.pdf title"
grep -q '^Creator: *apogee ' "$SCRATCH/info" || fail "report.pdf creator"
grep -q '^CreationDate:' "$SCRATCH/info" && fail "report.pdf has a creation date without SOURCE_DATE_EPOCH"
pdfinfo "$OUT/figures/trajectory.pdf" | grep -q '^Pages: *1$' || fail "a figure PDF is one page"
head -c 200 "$OUT/figures/atmosphere.svg" | grep -q '<svg' || fail "atmosphere.svg is not SVG"

# --- summary.json: the keys of fly --json and the studies' ranges
cp "$OUT/data/summary.json" "$SCRATCH/out"
json_check "abs(j['apogee_m'] / 1145e3 - 1) < 1e-3 and len(j['stage_dv_mps']) == 3 and 'steps' in j"
json_check "j['grid']['flights'] == 378 and abs(j['grid']['apogee_min_m'] / 852e3 - 1) < 1e-3"
json_check "[round(s['apogee_min_m'] / 1e3) for s in j['stage_sweeps']] == [1004, 1016, 1089]"
json_check "[p['dt_s'] for p in j['convergence']] == [1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005]"
# the verification: Euler at dt = 0.01 s is below the converged apogee by about 0.2 km (the
# issue's estimate) and within the paper's four significant figures (0.05 %)
json_check "-573 < j['verification']['apogee_minus_converged_m'] < -100 and j['verification']['rtol'] == 1e-10"
json_check "j['verification']['us1976_apogee_m'] > 1e6 and j['verification']['table_log_apogee_m'] > 1e6"

# --- a second run is byte-identical
cp -R "$OUT" "$SCRATCH/first"
expect 0 "" "$APOGEE" report -o "$OUT" --format png,pdf,svg --quiet
diff -r "$SCRATCH/first" "$OUT" >"$SCRATCH/diff" || fail "a rerun differs: $(head -5 "$SCRATCH/diff")"

# --- the files are written on several threads: one thread and three give the same bytes
expect 0 "" "$APOGEE" report -o "$OUT" --format png,pdf,svg --quiet --threads 1
diff -r "$SCRATCH/first" "$OUT" >"$SCRATCH/diff" || fail "--threads 1 differs from the default: $(head -5 "$SCRATCH/diff")"
expect 0 "" "$APOGEE" report -o "$OUT" --format png,pdf,svg --quiet --threads 3
diff -r "$SCRATCH/first" "$OUT" >"$SCRATCH/diff" || fail "--threads 3 differs from the default: $(head -5 "$SCRATCH/diff")"
# a new file gets an ordinary new file's mode (0666 less the umask), whichever thread made it
if [ "$(umask)" = 0022 ]; then
	bad=$(find "$OUT" -type f ! -perm 0644)
	[ -z "$bad" ] || fail "files whose mode is not 0644 under umask 022: $bad"
fi

# --- a killed run leaves the previous report as it was
for delay in 0.2 0.6 0.9 1.1; do
	"$APOGEE" report -o "$OUT" --format png,pdf,svg --quiet >/dev/null 2>&1 &
	pid=$!
	sleep "$delay"
	kill -KILL "$pid" 2>/dev/null
	wait "$pid" 2>/dev/null
	diff -r "$SCRATCH/first" "$OUT" >/dev/null || fail "a run killed after $delay s changed the report"
done
# what SIGKILL may leave (once the studies are done): hidden temporary folders named with
# the dead process's PID, never the report; the next run of this target removes them
ls -a "$SCRATCH" | grep '\.tmp-' | grep -qv '^\.paper\.tmp-[0-9]*-......$' &&
	fail "SIGKILL left a temporary folder without its PID: $(ls -a "$SCRATCH" | grep '\.tmp-')"

# SIGTERM 0.3 s in (the handlers are installed before anything else): the run stops, says
# so, ends by the signal (143), cleans up after itself and the killed runs' folders
"$APOGEE" report -o "$OUT" --quiet >/dev/null 2>"$SCRATCH/err" &
pid=$!
sleep 0.3
kill -TERM "$pid"
wait "$pid"
status=$?
[ "$status" -eq 143 ] || fail "SIGTERM: exit status $status, expected 143"
grep -q "interrupted: .* left as it was" "$SCRATCH/err" || fail "SIGTERM: no message: $(cat "$SCRATCH/err")"
diff -r "$SCRATCH/first" "$OUT" >/dev/null || fail "an interrupted run changed the report"
ls -a "$SCRATCH" | grep -q "\.tmp-$pid-" && fail "SIGTERM left its temporary folder"
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$OUT" --quiet
ls -a "$SCRATCH" | grep -q '\.tmp-' && fail "the next run left the killed runs' folders: $(ls -a "$SCRATCH" | grep '\.tmp-')"

# an unwritable destination: status 1, a message, the previous contents intact
touch "$SCRATCH/a-file"
expect 1 "cannot create" "$APOGEE" report -o "$SCRATCH/a-file/report" --quiet
echo "keep me" >"$SCRATCH/not-a-folder" # misuse, refused before the studies: status 2
expect 2 "exists and is not a folder" "$APOGEE" report -o "$SCRATCH/not-a-folder" --quiet
[ "$(cat "$SCRATCH/not-a-folder")" = "keep me" ] || fail "a failed run replaced a file"
ls -a "$SCRATCH" | grep -q '\.tmp-' && fail "a failed run left a temporary folder"

# --- self-contained, and escaping of what the page inserts
ONE="$SCRATCH/small"
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$ONE" --self-contained --quiet
[ "$(grep -o 'src="data:image/png;base64,' "$ONE/index.html" | wc -l)" -eq 10 ] || fail "self-contained: 10 data URIs"
grep -q 'href="report.css"' "$ONE/index.html" && fail "self-contained: links the stylesheet"
grep -q '<style>' "$ONE/index.html" || fail "self-contained: no inline stylesheet"
[ -e "$ONE/report.css" ] && fail "self-contained: wrote report.css anyway"
tidy -e -q "$ONE/index.html" >"$SCRATCH/tidy" 2>&1 || fail "tidy (self-contained): $(cat "$SCRATCH/tidy")"
grep -qF '&lt;script&gt;alert(&quot;pwned&quot;)&lt;/script&gt; &amp; &lt;b&gt;bold&lt;/b&gt;' "$ONE/index.html" ||
	fail "the vehicle's name is not escaped"
grep -qF 'A &lt;small&gt; report &amp; &quot;quotes&quot;' "$ONE/index.html" || fail "the title is not escaped"
grep -q '<script\|<b>bold' "$ONE/index.html" && fail "markup from the inputs reached the page"

# another method and atmosphere, from the command line
TWO="$SCRATCH/us1976"
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$TWO" --method dopri5 --atmosphere us1976 --quiet
# the flight's default tolerances (flight.h: rtol 1e-9, atol 1e-6)
grep -qF "(DOPRI5, rtol 1e-09, atol 1e-06)" "$TWO/index.html" || fail "the dopri5 report does not say its method"
grep -qF "U.S. Standard Atmosphere 1976" "$TWO/index.html" || fail "the us1976 report does not name its atmosphere"
tidy -e -q "$TWO/index.html" >"$SCRATCH/tidy" 2>&1 || fail "tidy (us1976): $(cat "$SCRATCH/tidy")"
expect 2 "--method: 'heun' is not a method" "$APOGEE" report "$FIX/small-report.ini" -o "$TWO" --method heun

# SOURCE_DATE_EPOCH sets the PDF's creation date
SOURCE_DATE_EPOCH=86400 "$APOGEE" report "$FIX/small-report.ini" -o "$ONE" --quiet || fail "SOURCE_DATE_EPOCH run"
pdfinfo "$ONE/report.pdf" | grep -q '^CreationDate:.*1970' || fail "no creation date from SOURCE_DATE_EPOCH"

# --- bad input
expect 2 "no-such-report.ini: cannot open" "$APOGEE" report no-such-report
expect 2 "bad-report.ini:4: unknown key 'titel'" "$APOGEE" report "$FIX/bad-report.ini"
expect 2 "--format: 'bmp' is not a format" "$APOGEE" report --format png,bmp
expect 2 "unexpected argument" "$APOGEE" report a b

# --- a vehicle that never lifts off, and flights cut before their apogee: the texts say
# so, never "nan" (captions, alt text, summary.md; sweep's range line)
for o in "--payload 1e9" "--t-max 5"; do
	expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$SCRATCH/degenerate" $o --quiet
	! grep -qwi nan "$SCRATCH/degenerate/index.html" "$SCRATCH/degenerate/summary.md" ||
		fail "report $o writes nan: $(grep -owi '[^>.]*nan[^<.]*' "$SCRATCH/degenerate/index.html" | head -3)"
	grep -qF "Sweep: none of the 9 flights reaches its apogee." "$SCRATCH/degenerate/index.html" ||
		fail "report $o: the sweep's alt text does not say it has no apogee"
	[ "$o" = "--t-max 5" ] ||
		grep -qF "The vehicle does not climb (its thrust never exceeds its weight" "$SCRATCH/degenerate/index.html" ||
		fail "report $o: the Mach-altitude caption does not say the vehicle stays on the pad"
done
"$APOGEE" sweep --t-max 5 --mr1 half:max:1 >"$SCRATCH/sweep-cut" 2>/dev/null
grep -q "Trajectory Range:     not reached" "$SCRATCH/sweep-cut" || fail "sweep's range line: $(grep Range "$SCRATCH/sweep-cut")"

finish
