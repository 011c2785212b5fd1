#!/bin/sh
# report-layout.sh: the report page as a browser lays it out, with headless Chromium, at
# 1280 and 390 CSS pixels wide, light and dark: nothing pans sideways, a table wider than
# its box scrolls in that box (and at 1280 none is wider at all: no hidden columns),
# every figure shows at one scale, and every text colour reaches WCAG AA 4.5:1 on its
# background. tests/report-layout.js measures a copy of the page, inside a frame of the
# width wanted (headless windows are at least 500 px wide); for the paper's report and
# for a 3-DOF flight to orbit (whose own figures and orbit table are checked here too). Screenshots of the four
# views are kept in tests/report-layout.tmp/ when LAYOUT_KEEP=1. Skipped without Chromium.
. "${top_srcdir:-.}/tests/lib.sh"

CHROMIUM=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
[ -n "$CHROMIUM" ] || { echo "no chromium: skipped"; rm -rf "$SCRATCH"; exit 77; }
unset DISPLAY WAYLAND_DISPLAY

# the paper's report, and a flight that is not vertical: the air-launched Pegasus XL to
# orbit (3-DOF), with its path, ground track and orbit table, at a coarse step
expect 0 "" "$APOGEE" report -o "$SCRATCH/paper" --quiet
printf '[report]\nname = air\ntitle = Pegasus XL air launch to orbit\nvehicle = pegasus-xl-air-launch\ndt_s = 0.05\n' \
	>"$SCRATCH/air.ini"
expect 0 "" "$APOGEE" report "$SCRATCH/air.ini" -o "$SCRATCH/air" --quiet
for OUT in "$SCRATCH/paper" "$SCRATCH/air"; do
	sed 's#</body>#<script src="layout.js"></script></body>#' "$OUT/index.html" >"$OUT/measure.html"
	cp "$top_srcdir/tests/report-layout.js" "$OUT/layout.js"
done

# what only the flight that is not vertical shows: its three figures (and their phone
# variants), the orbit table with a row per burnout, the orbit reached and the end, in
# the page and in the PDF; the paper's page has none of it and says "flown straight up"
for fig in path ground-track path-speed; do
	[ -s "$SCRATCH/air/figures/$fig.png" ] && [ -s "$SCRATCH/air/figures/$fig-narrow.png" ] ||
		fail "air launch: figures/$fig.png or its narrow variant is missing"
	grep -q "id=\"fig-$fig\"" "$SCRATCH/air/index.html" || fail "air launch: index.html lacks the $fig figure"
	[ -e "$SCRATCH/paper/figures/$fig.png" ] && fail "the vertical flight's report has a $fig figure"
done
rows=$(sed -n '/<section id="orbit">/,/<\/section>/p' "$SCRATCH/air/index.html" | grep -c '^<tr><td')
[ "$rows" = 5 ] || fail "air launch: the orbit table has $rows rows, not 5 (three burnouts, orbit reached, end)"
grep -q '<a href="#orbit">Orbit</a>' "$SCRATCH/air/index.html" || fail "air launch: no Orbit entry in the contents"
grep -q 'flown straight up' "$SCRATCH/air/index.html" && fail "air launch: the page says 'flown straight up'"
grep -q 'id="orbit"' "$SCRATCH/paper/index.html" && fail "the vertical flight's page has an orbit section"
grep -q 'flown straight up' "$SCRATCH/paper/index.html" || fail "the vertical flight's page lost 'flown straight up'"
if command -v pdftotext >/dev/null; then
	pdftotext "$SCRATCH/air/report.pdf" "$SCRATCH/air.txt"
	grep -q 'The osculating orbit' "$SCRATCH/air.txt" && grep -q 'Orbit reached' "$SCRATCH/air.txt" ||
		fail "air launch: report.pdf lacks the orbit table"
	grep -q 'Ground track' "$SCRATCH/air.txt" || fail "air launch: report.pdf lacks the ground track"
fi
checks=$((checks + 1))

# abs PATH: PATH made absolute (Chromium's file URLs and profile need it)
abs() { case $1 in /*) echo "$1" ;; *) echo "$(pwd)/$1" ;; esac; }

# chrome WIDTH THEME ARGS...: headless Chromium at WIDTH in THEME (light or dark)
chrome() {
	w=$1 theme=$2
	shift 2
	set -- --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$(abs "$SCRATCH")/profile" \
		--window-size=$((w < 500 ? 500 : w)),2400 "$@"
	[ "$theme" = dark ] && set -- --force-dark-mode --blink-settings=preferredColorScheme=0 "$@"
	[ "$theme" = light ] && set -- --blink-settings=preferredColorScheme=1 "$@"
	timeout 120 "$CHROMIUM" --headless "$@" 2>>"$SCRATCH/chromium.err"
}

for OUT in "$SCRATCH/paper" "$SCRATCH/air"; do
name=$(basename "$OUT")
for w in 1280 390; do
	cat >"$OUT/frame-$w.html" <<EOF
<!DOCTYPE html><html><head><meta charset="utf-8"><title>frame</title>
<style>body { margin: 0 } iframe { border: 0; width: ${w}px; height: 2400px; display: block }</style></head>
<body><iframe src="measure.html"></iframe><pre id="result">no measurement</pre>
<script>addEventListener("message", function (e) { document.getElementById("result").textContent = e.data; });</script>
</body></html>
EOF
	for theme in light dark; do
		chrome "$w" "$theme" --virtual-time-budget=20000 --dump-dom "file://$(abs "$OUT")/frame-$w.html" |
			sed -n '/<pre id="result">/,/<\/pre>/p' | sed 's/<[^>]*>//g' >"$SCRATCH/m-$name-$w-$theme"
		checks=$((checks + 1))
		grep -q '^ok   page width' "$SCRATCH/m-$name-$w-$theme" || fail "$name, $w px, $theme: the page pans sideways or was not measured: $(head -c 300 "$SCRATCH/m-$name-$w-$theme")"
		grep -q '^ok   table' "$SCRATCH/m-$name-$w-$theme" || fail "$name, $w px, $theme: no table measured"
		grep -q '^ok   figure' "$SCRATCH/m-$name-$w-$theme" || fail "$name, $w px, $theme: no figure measured"
		grep -q '^ok   text' "$SCRATCH/m-$name-$w-$theme" || fail "$name, $w px, $theme: no text measured"
		grep '^FAIL' "$SCRATCH/m-$name-$w-$theme" | while read -r l; do echo "FAIL: $name, $w px, $theme: $l"; done
		grep -q '^FAIL' "$SCRATCH/m-$name-$w-$theme" && failures=$((failures + 1))
		[ "${LAYOUT_VERBOSE:-0}" = 1 ] && sed "s/^/$name $w $theme: /" "$SCRATCH/m-$name-$w-$theme"
		if [ "${LAYOUT_KEEP:-0}" = 1 ]; then
			chrome "$w" "$theme" --virtual-time-budget=10000 --screenshot="$(abs "$SCRATCH")/shot-$name-$w-$theme.png" \
				"file://$(abs "$OUT")/frame-$w.html" >/dev/null
		fi
	done
done
done

if [ "${LAYOUT_KEEP:-0}" = 1 ]; then
	echo "$checks views measured, $failures failures; screenshots in $SCRATCH"
	[ "$failures" -eq 0 ] || exit 1
	exit 0
fi
finish
