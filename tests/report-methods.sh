#!/bin/sh
# report-methods.sh: the report of each method (euler, rk4, dopri5) end to end: no 'nan'
# anywhere, the convergence study varies the method's own quantity (time step or
# tolerance) and says so, the page and the PDF name the method and step actually flown;
# the comparison with the paper only for the paper's run; report.pdf's pages, tables,
# page numbers and outline; a self-contained page that works alone.
. "${top_srcdir:-.}/tests/lib.sh"

for tool in python3 tidy pdfinfo pdftotext; do
	command -v "$tool" >/dev/null || { echo "$tool is needed (./bootstrap installs it)"; exit 99; }
done
unset DISPLAY WAYLAND_DISPLAY SOURCE_DATE_EPOCH

# the varied quantity's header, the step text the page and PDF must show (flight.h's
# defaults for dopri5: rtol 1e-9, atol 1e-6; the definition's dt_s = 0.05 otherwise)
for case in "euler|Time step dt (s)|Euler, dt = 0.05 s" "rk4|Time step dt (s)|RK4, dt = 0.05 s" \
	"dopri5|Relative tolerance rtol|DOPRI5, rtol 1e-09, atol 1e-06"; do
	m=${case%%|*}
	rest=${case#*|}
	head=${rest%%|*}
	step=${rest#*|}
	OUT="$SCRATCH/$m"
	expect 0 "" "$APOGEE" report "$FIX/methods-report.ini" -o "$OUT" --method "$m" --quiet
	for f in "$OUT/index.html" "$OUT/data/summary.json"; do
		grep -qiw 'nan' "$f" && fail "$m: 'nan' in $(basename "$f"): $(grep -oiw '.\{30\}nan.\{30\}' "$f" | head -2)"
	done
	tidy -e -q "$OUT/index.html" >"$SCRATCH/tidy" 2>&1 || fail "$m: tidy: $(cat "$SCRATCH/tidy")"
	python3 - "$OUT/index.html" "$head" "$step" <<'PY' || fail "$m: the convergence section or the method text"
import html.parser, sys
page, head, step = sys.argv[1], sys.argv[2], sys.argv[3]
class P(html.parser.HTMLParser):
    def __init__(s):
        super().__init__(); s.sec = None; s.th = []; s.rows = 0; s.intd = False; s.text = []
    def handle_starttag(s, tag, a):
        a = dict(a)
        if tag == "section": s.sec = a.get("id")
        if s.sec == "convergence" and tag == "th": s.intd = True; s.th.append("")
        if s.sec == "convergence" and tag == "tr" and s.th: s.rows += 1
    def handle_endtag(s, tag):
        if tag == "th": s.intd = False
    def handle_data(s, d):
        s.text.append(d)
        if s.intd: s.th[-1] += d
p = P(); src = open(page, encoding="utf-8").read(); p.feed(src)
text = " ".join(" ".join(p.text).split())
ok = p.th and p.th[0] == head
ok = ok and ("RHS evaluations" in p.th and "Error vs converged (m)" in p.th)
ok = ok and ("(%s)" % step) in text and ("Method " + step) in text.replace("Method\n", "Method ")
if not ok: print(p.th, file=sys.stderr)
sys.exit(0 if ok else 1)
PY
	pdftotext "$OUT/report.pdf" "$SCRATCH/$m.txt" || fail "$m: pdftotext"
	grep -qF "$step" "$SCRATCH/$m.txt" || fail "$m: the PDF does not name '$step'"
	grep -qi 'dopri5, dt =' "$SCRATCH/$m.txt" && fail "$m: the PDF gives dopri5 a time step"
	grep -qF "$head" "$SCRATCH/$m.txt" || fail "$m: the PDF's convergence table does not name '$head'"
done

# --- the convergence studies, against theory and the paper's model (MODEL.md)
cp "$SCRATCH/euler/data/summary.json" "$SCRATCH/out"
# the dt list flown, not the rtol list
json_check "[p['dt_s'] for p in j['convergence']] == [0.2, 0.1, 0.05, 0.02]"
# the reference is DOPRI5 at 1e-12, and an independent integrator agrees with it to 1 m:
# RK4 at dt 0.002 s (fourth order), flown here
expect 0 "" "$APOGEE" fly --method rk4 --dt 0.002 --json
rk4=$(python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['apogee_m']))" "$SCRATCH/out")
cp "$SCRATCH/euler/data/summary.json" "$SCRATCH/out"
json_check "abs(j['convergence_reference']['apogee_m'] - $rk4) < 1 and j['convergence_reference']['rtol'] == 1e-12"
# Euler is first order: the error falls as evals^-1 (observed order within 10 %)
json_check "0.9 < -math.log(abs(j['convergence'][-1]['apogee_m'] - j['convergence_reference']['apogee_m']) / \
abs(j['convergence'][0]['apogee_m'] - j['convergence_reference']['apogee_m'])) / \
math.log(j['convergence'][-1]['rhs_evals'] / j['convergence'][0]['rhs_evals']) < 1.1"
cp "$SCRATCH/dopri5/data/summary.json" "$SCRATCH/out"
# dopri5 flies the definition's tolerances, never the time steps, and gets closer with each
json_check "[p['rtol'] for p in j['convergence']] == [1e-6, 1e-8, 1e-10] and all('dt_s' not in p for p in j['convergence'])"
json_check "all(abs(a['apogee_m'] - j['convergence_reference']['apogee_m']) > abs(b['apogee_m'] - \
j['convergence_reference']['apogee_m']) for a, b in zip(j['convergence'], j['convergence'][1:]))"
# a dopri5 definition with time steps only gets the default tolerances, 1e-4 ... 1e-11
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$SCRATCH/d5-default" --method dopri5 --quiet
cp "$SCRATCH/d5-default/data/summary.json" "$SCRATCH/out"
json_check "[p['rtol'] for p in j['convergence']] == [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]"
grep -qF "Convergence tolerances" "$SCRATCH/d5-default/index.html" || fail "the inputs do not list the tolerances"
# a tolerance must be between 0 and 1
printf '[report]\nvehicle = pegasus-xl\n[convergence]\nrtol = 1e-6, 2\n' >"$SCRATCH/bad-rtol.ini"
expect 2 "rtol: 2 is not a tolerance between 0 and 1" "$APOGEE" report "$SCRATCH/bad-rtol.ini" -o "$SCRATCH/x"
printf '[report]\nvehicle = pegasus-xl\n[convergence]\ntol = 1e-6\n' >"$SCRATCH/bad-key.ini"
expect 2 "unknown key 'tol' in [convergence] (expected dt_s or rtol)" "$APOGEE" report "$SCRATCH/bad-key.ini" \
	-o "$SCRATCH/x"

# --- the comparison with the paper: its run only (data/reference/paper.ini [conditions])
grep -qF 'No comparison with the paper' "$SCRATCH/rk4/index.html" ||
	fail "an RK4 report compares with the paper's Euler run"
grep -qF "its run flies Euler, dt = 0.01 s, this one RK4, dt = 0.05 s" "$SCRATCH/rk4/index.html" ||
	fail "the RK4 report does not say why there is no comparison"
expect 0 "" "$APOGEE" report "$FIX/other-payload.ini" -o "$SCRATCH/payload" --quiet
grep -qF "its run carries 3000 kg, this one 1000 kg" "$SCRATCH/payload/index.html" ||
	fail "a 1000 kg report does not say why there is no comparison"
grep -q '+[0-9]\{3,\}\.[0-9]* %' "$SCRATCH/payload/index.html" && fail "a 1000 kg report shows a comparison"
pdftotext "$SCRATCH/payload/report.pdf" - | grep -qF "its run carries 3000 kg" || fail "the PDF does not say why"
# the paper's own definition, flown as the paper flew it, compares (report.sh checks the
# numbers); with the same run described by a definition of one's own it compares too
printf '[report]\nname = mine\nvehicle = pegasus-xl\nmethod = euler\ndt_s = 0.01\ntrace_interval_s = 1\nreference = paper\n' \
	>"$SCRATCH/mine.ini"
expect 0 "" "$APOGEE" report "$SCRATCH/mine.ini" -o "$SCRATCH/mine" --quiet
grep -qF '<td class="num">1145.138</td>' "$SCRATCH/mine/index.html" || fail "the paper's run is not compared"
grep -qF 'No comparison' "$SCRATCH/mine/index.html" && fail "the paper's run is said not to compare"
# a coarser grid and coarser stage sweeps than the paper's Fig. 5 and Fig. 8 (steps 1 and
# 0.1): their rows are left out, and the page says why
printf '[grid]\nmr1 = half:max:4\nmr2 = half:max:4\nmr3 = half:max:4\n[stage sweeps]\nrange = half:max:2\n' \
	>>"$SCRATCH/mine.ini"
expect 0 "" "$APOGEE" report "$SCRATCH/mine.ini" -o "$SCRATCH/coarse" --quiet
grep -qF '<td>Fig. 5 grid' "$SCRATCH/coarse/index.html" && fail "a coarser grid is compared with the paper's Fig. 5"
grep -qF '<td>Fig. 8 stage 1' "$SCRATCH/coarse/index.html" && fail "coarser sweeps are compared with the paper's Fig. 8"
grep -qF "Left out of the comparison: its grid runs every stage over half:max:1" "$SCRATCH/coarse/index.html" ||
	fail "the page does not say why the grid's rows are left out"
grep -qF '<td class="num">1145.138</td>' "$SCRATCH/coarse/index.html" || fail "the flight itself is not compared"

# --- the motors table: Isp = total impulse / (propellant x g0) from the catalog's own units
# (lbf s / lbm is seconds): 9,737,000 / 33,121 = 294.0, 2,518,000 / 8,650 = 291.1,
# 491,000 / 1,699 = 289.0 (MODEL.md's catalog table)
python3 - "$SCRATCH/euler/index.html" <<'PY' || fail "the motors table's Isp column"
import re, sys
page = open(sys.argv[1], encoding="utf-8").read()
sec = page[page.index('<section id="inputs">'):page.index('</section>')]
heads = re.findall(r'<th scope="col"[^>]*>([^<]*)</th>', sec)
k = heads.index("Isp (s)")
rows = [re.findall(r'<td[^>]*>([^<]*)</td>', r) for r in re.findall(r'<tr><td.*?</tr>', sec, re.S)]
sys.exit(0 if [r[k] for r in rows] == ["294.0", "291.1", "289.0"] else 1)
PY

# --- the page structure: every table scrolls in its own box, every figure links to its file
python3 - "$SCRATCH/euler" <<'PY' || fail "a table outside div.table-scroll or a figure without its link"
import html.parser, os, sys
out = sys.argv[1]
class P(html.parser.HTMLParser):
    def __init__(s):
        super().__init__(); s.stack = []; s.bad = 0; s.tables = 0; s.imgs = 0
    def handle_starttag(s, tag, a):
        a = dict(a)
        if tag == "table":
            s.tables += 1
            s.bad += not (s.stack and s.stack[-1][0] == "div" and s.stack[-1][1].get("class") == "table-scroll")
        if tag == "img":
            s.imgs += 1
            # <a href><picture><source><img></picture></a>: the link holds the picture
            up = [t for t in s.stack if t[0] not in ("picture",)]
            link = up[-1] if up and up[-1][0] == "a" else None
            s.bad += not (link and link[1].get("href") == a["src"] and os.path.isfile(os.path.join(out, a["src"])))
        if tag not in ("img", "meta", "link", "br", "source"): s.stack.append((tag, a))
    def handle_endtag(s, tag):
        while s.stack and s.stack.pop()[0] != tag: pass
p = P(); p.feed(open(os.path.join(out, "index.html"), encoding="utf-8").read())
sys.exit(0 if p.bad == 0 and p.tables >= 8 and p.imgs > 0 else 1)
PY

# --- report.pdf: page 1 holds the inputs and the flight data, every page its number, the
# tables are there as text, and every section is an outline entry
PDF="$SCRATCH/euler/report.pdf"
pages=$(pdfinfo "$PDF" | sed -n 's/^Pages: *//p')
pdftotext -f 1 -l 1 "$PDF" "$SCRATCH/page1.txt"
for s in Inputs "Flight data" "Euler, dt = 0.05 s" "Maximum altitude" "page 1 of $pages"; do
	grep -qF "$s" "$SCRATCH/page1.txt" || fail "report.pdf page 1 lacks '$s'"
done
n=$(pdftotext "$PDF" - | grep -c "^page [0-9]* of $pages\$")
[ "$n" -eq "$pages" ] || fail "report.pdf: $n of $pages pages are numbered"
pdftotext "$PDF" "$SCRATCH/all.txt"
for s in "Delta-v" "Isp" "RHS evaluations" "Gravity loss" "Mach, descent"; do
	grep -qF "$s" "$SCRATCH/all.txt" || fail "report.pdf lacks the table with '$s'"
done
python3 - "$PDF" "$SCRATCH/paper-outline" <<'PY' || fail "report.pdf outline: $(cat "$SCRATCH/paper-outline")"
import re, sys
d = open(sys.argv[1], "rb").read()
# Cairo writes an ASCII title as a literal string and any other as UTF-16BE hex
titles = [re.sub(rb"\\(.)", rb"\1", t).decode("latin-1")
          for t in re.findall(rb"/Title \(((?:[^\\)]|\\.)*)\)", d)]
titles += [bytes.fromhex(h.decode()).decode("utf-16-be")
           for h in re.findall(rb"/Title <FEFF([0-9A-Fa-f]*)>", d)]
want = ["Inputs", "Flight data", "Stages", "Time-step convergence", "Verification", "Figures",
        "Figure 1. Time-step convergence (paper Fig. 3)"]
open(sys.argv[2], "w").write(repr(titles))
sys.exit(0 if b"/Outlines" in d and all(w in titles for w in want) else 1)
PY
# the paper's report holds the sweeps table too
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$SCRATCH/small" --quiet
pdftotext "$SCRATCH/small/report.pdf" - | grep -qF "Lowest apogee" || fail "report.pdf lacks the sweeps table"
# reruns are byte-identical
cp -R "$SCRATCH/small" "$SCRATCH/small-first"
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$SCRATCH/small" --quiet
diff -r "$SCRATCH/small-first" "$SCRATCH/small" >/dev/null || fail "a rerun of the small report differs"

# --- a user's own definition end to end: another vehicle (four stages) and payload, DOPRI5
# with a tolerance study, a grid and four stage sweeps
CU="$SCRATCH/custom"
expect 0 "" "$APOGEE" report "$FIX/custom-report.ini" -o "$CU" --quiet
tidy -e -q "$CU/index.html" >"$SCRATCH/tidy" 2>&1 || fail "tidy (custom): $(cat "$SCRATCH/tidy")"
grep -qi 'nan' "$CU/index.html" "$CU/data/summary.json" && fail "the custom report prints nan"
grep -qF "No comparison with the paper" "$CU/index.html" || fail "the custom report compares with the paper"
grep -qF "this one 800 kg" "$CU/index.html" || fail "the custom report does not say why it does not compare"
grep -qF "Relative tolerance rtol" "$CU/index.html" || fail "the custom convergence table is not by tolerance"
grep -qF "on stage 4 (Orion 38, purple)" "$CU/index.html" || fail "the stage sweeps do not name the fourth stage's motor"
for k in 1 2 3 4; do [ -s "$CU/data/stage-sweep-$k.csv" ] || fail "custom: no stage-sweep-$k.csv"; done
cp "$CU/data/summary.json" "$SCRATCH/out"
# the lighter payload on a bigger stack flies far above the paper's 1,145 km
json_check "j['payload_kg'] == 800 and j['method'] == 'dopri5' and j['apogee_m'] > 2 * 1145e3"
pdftotext "$CU/report.pdf" "$SCRATCH/custom.txt"
grep -qF "DOPRI5, rtol 1e-09, atol 1e-06" "$SCRATCH/custom.txt" || fail "the custom PDF does not name its method"
grep -q "Euler" "$CU/index.html" && grep -v "its run flies Euler" "$CU/index.html" | grep -q "Euler" &&
	fail "the custom (dopri5) page says Euler outside the comparison note"

# --- a flight cut short before its apogee: the page says "not reached", never nan
TM="$SCRATCH/tmax"
expect 0 "" "$APOGEE" report "$FIX/other-payload.ini" -o "$TM" --t-max 300 --quiet
grep -qi 'nan' "$TM/index.html" "$TM/data/summary.json" && fail "a report cut short at 300 s prints nan"
pdftotext "$TM/report.pdf" - | grep -qi 'nan' && fail "the PDF of a report cut short at 300 s prints nan"
grep -qF "not reached" "$TM/index.html" || fail "a report cut short at 300 s does not say 'not reached'"
grep -qF "Highest altitude reached" "$TM/index.html" || fail "a report cut short does not give the highest altitude"
grep -qF ", with command-line overrides (--t-max 300)</h1>" "$TM/index.html" ||
	fail "an overridden run keeps the definition's title as is, or does not name the override"
grep -qF "the paper's &ldquo;Best Flight Data" "$TM/index.html" && fail "a run that is not the paper's calls itself the paper's"

# --- a title too long for its 255 bytes: cut at a whole UTF-8 character, ending "...)"
# (a vehicle in a folder named with 100 two-byte characters, so a cut can fall inside one)
LONG="$SCRATCH/$(python3 -c 'print("\u00e9" * 100)')"
mkdir -p "$LONG"
cp "$top_srcdir/data/vehicles/pegasus-xl.ini" "$LONG/v.ini"
expect 0 "" "$APOGEE" report -o "$SCRATCH/longtitle" --vehicle "$LONG/v.ini" --payload 2000 --t-max 1 --quiet --yes
python3 - "$SCRATCH/longtitle/index.html" <<'PY' || fail "a long title is not cut to 255 bytes of whole characters ending '...)'"
import html, re, sys
page = open(sys.argv[1], "rb").read().decode("utf-8")  # a split character fails here
t = html.unescape(re.search(r"<h1>(.*?)</h1>", page, re.S).group(1))
assert t.endswith("...)") and len(t.encode()) <= 255, (len(t.encode()), t[-20:])
assert ", with command-line overrides (--vehicle " in t, t
PY

# --- self-contained: index.html alone works, and nothing else is written
ONE="$SCRATCH/one"
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$ONE" --self-contained --quiet
[ "$(ls -A "$ONE")" = "index.html" ] || fail "self-contained wrote more than index.html: $(ls -A "$ONE" | tr '\n' ' ')"
mkdir "$SCRATCH/published"
cp "$ONE/index.html" "$SCRATCH/published/"
python3 - "$SCRATCH/published/index.html" <<'PY' || fail "self-contained: a link that needs another file"
import html.parser, sys
class P(html.parser.HTMLParser):
    def __init__(s):
        super().__init__(); s.bad = []; s.data = 0
    def handle_starttag(s, tag, a):
        for k, v in a:
            if k in ("href", "src") and v is not None:
                if v.startswith("data:"): s.data += 1
                elif not v.startswith("#"): s.bad.append(v)
p = P(); p.feed(open(sys.argv[1], encoding="utf-8").read())
if p.bad: print(p.bad, file=sys.stderr)
sys.exit(0 if not p.bad and p.data >= 9 + 6 else 1)
PY
grep -qF 'data:text/csv;base64,' "$ONE/index.html" || fail "self-contained: the CSVs are not embedded"
grep -qF '<source media="(max-width: 40rem)" srcset="data:image/png;base64,' "$ONE/index.html" ||
	fail "self-contained: no phone-sized figures"
tidy -e -q "$ONE/index.html" >"$SCRATCH/tidy" 2>&1 || fail "tidy (self-contained): $(cat "$SCRATCH/tidy")"
# asked for, the figures' PDF files are written, and the page embeds them too
expect 0 "" "$APOGEE" report "$FIX/small-report.ini" -o "$ONE" --self-contained --format pdf --quiet
[ -s "$ONE/figures/trajectory.pdf" ] || fail "self-contained --format pdf: no figures/trajectory.pdf"
[ -e "$ONE/figures/trajectory.png" ] && fail "self-contained --format pdf: wrote the PNGs it embeds"
grep -q 'href="figures/' "$ONE/index.html" && fail "self-contained --format pdf: links figures/"

finish
