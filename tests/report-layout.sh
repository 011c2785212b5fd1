#!/bin/sh
# report-layout.sh: the report page as a browser lays it out, with headless Chromium, at
# 1280 and 390 CSS pixels wide, light and dark: nothing pans sideways, a table wider than
# its box scrolls in that box (and at 1280 none is wider at all: no hidden columns),
# every figure shows at one scale, and every text colour reaches WCAG AA 4.5:1 on its
# background. tests/report-layout.js measures a copy of the page, inside a frame of the
# width wanted (headless windows are at least 500 px wide). Screenshots of the four
# views are kept in tests/report-layout.tmp/ when LAYOUT_KEEP=1. Skipped without Chromium.
. "${top_srcdir:-.}/tests/lib.sh"

CHROMIUM=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
[ -n "$CHROMIUM" ] || { echo "no chromium: skipped"; rm -rf "$SCRATCH"; exit 77; }
unset DISPLAY WAYLAND_DISPLAY

OUT="$SCRATCH/paper"
expect 0 "" "$APOGEE" report -o "$OUT" --quiet
sed 's#</body>#<script src="layout.js"></script></body>#' "$OUT/index.html" >"$OUT/measure.html"
cp "$top_srcdir/tests/report-layout.js" "$OUT/layout.js"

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
			sed -n '/<pre id="result">/,/<\/pre>/p' | sed 's/<[^>]*>//g' >"$SCRATCH/m-$w-$theme"
		checks=$((checks + 1))
		grep -q '^ok   page width' "$SCRATCH/m-$w-$theme" || fail "$w px, $theme: the page pans sideways or was not measured: $(head -c 300 "$SCRATCH/m-$w-$theme")"
		grep -q '^ok   table' "$SCRATCH/m-$w-$theme" || fail "$w px, $theme: no table measured"
		grep -q '^ok   figure' "$SCRATCH/m-$w-$theme" || fail "$w px, $theme: no figure measured"
		grep -q '^ok   text' "$SCRATCH/m-$w-$theme" || fail "$w px, $theme: no text measured"
		grep '^FAIL' "$SCRATCH/m-$w-$theme" | while read -r l; do echo "FAIL: $w px, $theme: $l"; done
		grep -q '^FAIL' "$SCRATCH/m-$w-$theme" && failures=$((failures + 1))
		[ "${LAYOUT_VERBOSE:-0}" = 1 ] && sed "s/^/$w $theme: /" "$SCRATCH/m-$w-$theme"
		if [ "${LAYOUT_KEEP:-0}" = 1 ]; then
			chrome "$w" "$theme" --virtual-time-budget=10000 --screenshot="$(abs "$SCRATCH")/shot-$w-$theme.png" \
				"file://$(abs "$OUT")/frame-$w.html" >/dev/null
		fi
	done
done

if [ "${LAYOUT_KEEP:-0}" = 1 ]; then
	echo "$checks views measured, $failures failures; screenshots in $SCRATCH"
	[ "$failures" -eq 0 ] || exit 1
	exit 0
fi
finish
