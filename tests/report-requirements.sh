#!/bin/sh
# report-requirements.sh: a definition's [requirements] end to end. The limits come from the
# paper's run (apogee 1,145 km at 642 s, above 100 km from 90 s): a definition whose
# requirements all hold exits 0; one with a requirement the paper's vehicle cannot meet
# (apogee 1200 km) exits 3 with the whole report written, the failure in the compliance
# table, summary.json, summary.md and the JUnit XML; a statistic without a dispersion is
# not evaluated and exits 3 too. The JUnit files are valid against Jenkins' JUnit schema
# (tests/fixtures/junit.xsd). Bad requirements are named by file and line, exit 2.
. "${top_srcdir:-.}/tests/lib.sh"

command -v xmllint >/dev/null || { echo "SKIP: xmllint (Debian libxml2-utils) is missing"; exit 77; }
command -v python3 >/dev/null || { echo "python3 is needed (./bootstrap installs it)"; exit 99; }
XSD="$FIX/junit.xsd"

# the paper's vehicle and run, flight only (no studies), and its verification
def() { # NAME REQUIREMENT-LINES
	printf '[report]\nname = %s\ntitle = Requirements <%s> & "co"\nvehicle = pegasus-xl\nmethod = euler\ndt_s = 0.01\n' \
		"$1" "$1" >"$SCRATCH/$1.ini"
	printf '\n[verification]\nrtol = 1e-8\n\n[requirements]\n%s\n' "$2" >>"$SCRATCH/$1.ini"
}
PASS='R-001 = apogee_m >= 1000 km
R-001.text = Apogee above 1000 km & "the <paper'"'"'s>"
R-002 = t_apogee_s <= 11 min
R-003 = t_karman_up_s <= 100
R-004 = q_max_ascent_pa <= 1 MPa'
def pass "$PASS"
def fail "$PASS
R-005 = apogee_m >= 1200 km
R-005.text = Apogee above 1200 km"
def stat "$PASS
R-006 = apogee_m >= 1000 km at P5"

# --- all pass: exit 0, the table opens the page, JUnit valid with no failure
expect 0 "requirements: All 4 requirements pass." "$APOGEE" report "$SCRATCH/pass.ini" -o "$SCRATCH/pass" \
	--junit "$SCRATCH/pass.xml"
xmllint --noout --schema "$XSD" "$SCRATCH/pass.xml" 2>"$SCRATCH/xmllint" ||
	fail "pass.xml is not valid JUnit XML: $(cat "$SCRATCH/xmllint")"
grep -qF '<testsuites name="apogee report pass" tests="' "$SCRATCH/pass.xml" || fail "pass.xml: no <testsuites>"
grep -qF 'failures="0"' "$SCRATCH/pass.xml" || fail "pass.xml: a failure where all pass"
grep -qF '<testsuite name="verification"' "$SCRATCH/pass.xml" || fail "pass.xml: no verification suite"
python3 - "$SCRATCH/pass" <<'PY' || fail "pass: the page or summary.json"
import json, sys
out = sys.argv[1]
page = open(out + "/index.html", encoding="utf-8").read()
# the compliance table right after the lede, before the contents
assert page.index('</header>') < page.index('id="requirements"') < page.index('<nav aria-label="Contents">'), "order"
assert page.count('class="badge pass">\u2713 PASS<') == 4, "four PASS badges"
assert "Apogee above 1000 km &amp; &quot;the &lt;paper&#39;s&gt;&quot;" in page or \
       "Apogee above 1000 km &amp; &quot;the &lt;paper's&gt;&quot;" in page, "the text escaped"
j = json.load(open(out + "/data/summary.json"))
r = j["requirements"]
assert [x["id"] for x in r] == ["R-001", "R-002", "R-003", "R-004"] and all(x["pass"] for x in r), r
# the paper's 1,145 km: 145 km above 1000 km, within its 0.1 %
assert r[0]["key"] == "apogee_m" and r[0]["op"] == ">=" and r[0]["limit"] == 1e6 and r[0]["statistic"] is None
assert r[0]["achieved"] == j["apogee_m"] and abs(r[0]["margin"] - 145e3) <= 1145, r[0]
assert r[1]["limit"] == 660 and r[1]["margin"] == 660 - j["t_apogee_s"]    # 11 min
assert r[3]["limit"] == 1e6                                                # 1 MPa
PY

# --- one fails: exit 3, and the report is written all the same
rm -rf "$SCRATCH/fail"
expect 3 "requirements: 1 of 5 requirements fails: R-005." "$APOGEE" report "$SCRATCH/fail.ini" -o "$SCRATCH/fail" \
	--junit "$SCRATCH/fail.xml" --quiet
for f in index.html report.pdf report.css summary.md data/summary.json data/trajectory.csv; do
	[ -s "$SCRATCH/fail/$f" ] || fail "exit 3 but $f is not written"
done
xmllint --noout --schema "$XSD" "$SCRATCH/fail.xml" 2>"$SCRATCH/xmllint" ||
	fail "fail.xml is not valid JUnit XML: $(cat "$SCRATCH/xmllint")"
python3 - "$SCRATCH/fail" "$SCRATCH/fail.xml" <<'PY' || fail "fail: the page, summary.json, summary.md or JUnit"
import json, sys, xml.etree.ElementTree as ET
out, xml = sys.argv[1:]
page = open(out + "/index.html", encoding="utf-8").read()
assert '<p class="verdict fail"><strong>\u2717 FAIL</strong> 1 of 5 requirements fails: R-005.</p>' in page
assert 'class="badge fail">\u2717 FAIL<' in page
j = json.load(open(out + "/data/summary.json"))
r = {x["id"]: x for x in j["requirements"]}
assert not r["R-005"]["pass"] and r["R-005"]["margin"] == j["apogee_m"] - 1.2e6 < 0, r["R-005"]
md = open(out + "/summary.md", encoding="utf-8").read()
assert md.count("\n") < 60 and len(md.encode()) < 4096, (md.count("\n"), len(md.encode()))
assert "\u274c FAIL" in md and "| \u274c FAIL | R-005 | Apogee above 1200 km |" in md, md
assert "| Apogee |" in md and "| Stage 1 delta-v |" in md
t = ET.parse(xml).getroot()
assert t.tag == "testsuites" and t.get("failures") == "1", t.attrib
suites = {s.get("name"): s for s in t}
cases = suites["requirements"].findall("testcase")
assert len(cases) == 5 and cases[4].get("name") == "R-005 apogee_m >= 1200 km", [c.get("name") for c in cases]
f = cases[4].find("failure")
assert f is not None and f.get("message").startswith("required \u2265 1200.000 km, achieved "), f.attrib
assert all(c.find("failure") is None for c in cases[:4])
assert len(suites["verification"].findall("testcase")) >= 10
PY
# pdftotext, when there: the table is on the PDF's first page
if command -v pdftotext >/dev/null; then
	pdftotext -f 1 -l 1 "$SCRATCH/fail/report.pdf" "$SCRATCH/page1.txt"
	for s in Requirements "1 of 5 requirements fails: R-005." "R-005" "Apogee above 1200 km" "FAIL"; do
		grep -qF "$s" "$SCRATCH/page1.txt" || fail "report.pdf page 1 lacks '$s'"
	done
fi

# --- a statistic without a dispersion: not evaluated, exit 3
expect 3 "1 of 5 requirements not evaluated: R-006." "$APOGEE" report "$SCRATCH/stat.ini" -o "$SCRATCH/stat" \
	--junit "$SCRATCH/stat.xml"
grep -qF "not evaluated: the report ran no dispersion" "$SCRATCH/stat/index.html" ||
	fail "stat: the page does not say why R-006 is not evaluated"
grep -qF '<failure message="not evaluated: the report ran no dispersion"' "$SCRATCH/stat.xml" ||
	fail "stat.xml: R-006 is not a failure"
xmllint --noout --schema "$XSD" "$SCRATCH/stat.xml" 2>/dev/null || fail "stat.xml is not valid JUnit XML"

# --- bad requirements: file:line, the value, what is valid; exit 2, no report
def badkey 'R-001 = apogee_km >= 1000'
expect 2 "badkey.ini:12: R-001: no output 'apogee_km' (did you mean apogee_m" \
	"$APOGEE" report "$SCRATCH/badkey.ini" -o "$SCRATCH/badkey" --quiet
[ -e "$SCRATCH/badkey" ] && fail "a bad requirement left a report"
def nounit 'R-001 = apogee_km >= 1000 km'
expect 2 "nounit.ini:12: R-001: 'km': apogee_km takes no unit (its name ends in none of _m, _s," \
	"$APOGEE" report "$SCRATCH/nounit.ini" --quiet
def badunit 'R-001 = apogee_m >= 1000 kPa'
expect 2 "badunit.ini:12: R-001: 'kPa' is not a unit of apogee_m, a length (expected m or km)" \
	"$APOGEE" report "$SCRATCH/badunit.ini" -o "$SCRATCH/badunit" --quiet
def badop 'R-001 = apogee_m => 1000 km'
expect 2 "badop.ini:12: R-001: '=>' is not a comparison (expected >=, <=, > or <)" \
	"$APOGEE" report "$SCRATCH/badop.ini" --quiet
def badnum 'R-001 = apogee_m >= lots km'
expect 2 "badnum.ini:12: R-001: 'lots' is not a number" "$APOGEE" report "$SCRATCH/badnum.ini" --quiet
def dup 'R-001 = apogee_m >= 1000 km
R-001 = apogee_m >= 900 km'
expect 2 "dup.ini:13: key 'R-001' given twice" "$APOGEE" report "$SCRATCH/dup.ini" --quiet
def badstat 'R-001 = apogee_m >= 1000 km at P3'
expect 2 "badstat.ini:12: R-001: 'P3' is not a statistic (expected mean, sd, P1, P5, P50, P95, P99, min or max)" \
	"$APOGEE" report "$SCRATCH/badstat.ini" --quiet

# --- --junit that cannot be written: exit 1 naming it; an empty name is misuse
expect 1 "$SCRATCH/no/such/dir/x.xml" "$APOGEE" report "$SCRATCH/pass.ini" -o "$SCRATCH/pass2" \
	--junit "$SCRATCH/no/such/dir/x.xml" --quiet
expect 2 "--junit: an empty file name" "$APOGEE" report "$SCRATCH/pass.ini" --junit ""

# --- --help documents the option and the status
run "$APOGEE" report --help
out_has "--junit FILE"
out_has "3 when one"
finish
