#!/bin/sh
# report-css.sh: the stylesheet's colours reach WCAG AA, computed from the file itself:
# every text colour (--fg, --muted, --accent) on every background (--bg, --panel) in
# each theme (light, dark, print) has a contrast ratio of at least 4.5:1, by the WCAG 2
# formula (relative luminance of sRGB, (L1 + 0.05) / (L2 + 0.05)). Every `color:` in
# the file must be one of those variables, so no pair goes unchecked.
. "${top_srcdir:-.}/tests/lib.sh"

CSS="$top_srcdir/templates/report.css"

# every text colour is a variable whose pairs are checked below
grep -o 'color: *[^;}]*' "$CSS" | grep -v 'background-color' | grep -vE 'color: *(var\(--(fg|muted|accent)\)|inherit)' |
	while read -r c; do echo "FAIL: $CSS: text colour '$c' is not var(--fg), var(--muted) or var(--accent)"; done |
	tee "$SCRATCH/colours"
[ -s "$SCRATCH/colours" ] && failures=$((failures + 1))

awk '
function hexval(h,   i, v) { v = 0; h = tolower(h); for (i = 1; i <= length(h); i++) v = v * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1; return v }
function lin(c) { c /= 255; return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ^ 2.4 }
function lum(hex,   r, g, b) {
	sub(/^#/, "", hex)
	if (length(hex) == 3) hex = substr(hex,1,1) substr(hex,1,1) substr(hex,2,1) substr(hex,2,1) substr(hex,3,1) substr(hex,3,1)
	r = hexval(substr(hex, 1, 2)); g = hexval(substr(hex, 3, 2)); b = hexval(substr(hex, 5, 2))
	return 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b)
}
# the theme a :root block belongs to: the @media it sits in
/@media *\(prefers-color-scheme: *dark\)/ { theme = "dark" }
/@media +print/ { theme = "print" }
/^:root|[ {]:root *\{/ { inroot = 1 }
inroot {
	line = $0
	while (match(line, /--[a-z0-9-]+: *#[0-9a-fA-F]+/)) {
		kv = substr(line, RSTART, RLENGTH); line = substr(line, RSTART + RLENGTH)
		split(kv, p, /: */)
		var[theme == "" ? "light" : theme, p[1]] = p[2]
	}
	if ($0 ~ /\}/) inroot = 0
}
# every text colour of 'texts' on every background of 'bgs' in every theme; returns the
# pairs below 4.5:1
function pairs(texts, bgs,   nt, ntext, nbg, themes, text, bg, t, i, j, th, f, b, lf, lb, r, bad) {
	nt = split("light dark print", themes, " "); ntext = split(texts, text, " "); nbg = split(bgs, bg, " ")
	for (t = 1; t <= nt; t++) for (i = 1; i <= ntext; i++) for (j = 1; j <= nbg; j++) {
		th = themes[t]
		f = ((th, text[i]) in var) ? var[th, text[i]] : var["light", text[i]]
		b = ((th, bg[j]) in var) ? var[th, bg[j]] : var["light", bg[j]]
		if (f == "" || b == "") { printf "FAIL: %s: %s or %s has no colour\n", th, text[i], bg[j]; bad++; continue }
		lf = lum(f); lb = lum(b)
		r = lf > lb ? (lf + 0.05) / (lb + 0.05) : (lb + 0.05) / (lf + 0.05)
		printf "%s %s: %s %s on %s %s: %.2f:1\n", (r >= 4.5 ? "ok  " : "FAIL:"), th, text[i], f, bg[j], b, r
		if (r < 4.5) bad++
	}
	return bad
}
END {
	bad = pairs("--fg --muted --accent", "--bg --panel")
	# the tints of the compliance table carry --fg and --muted text only
	bad += pairs("--fg --muted", "--pass-bg --fail-bg --not-bg")
	exit bad ? 1 : 0
}' "$CSS" >"$SCRATCH/ratios"
st=$?
checks=$((checks + 1))
[ "${CSS_VERBOSE:-0}" = 1 ] && cat "$SCRATCH/ratios"
grep '^FAIL' "$SCRATCH/ratios"
[ "$st" -eq 0 ] || fail "contrast below WCAG AA (4.5:1): see above"
[ "$(grep -c '^ok' "$SCRATCH/ratios")" -eq 36 ] || fail "expected 36 colour pairs, got: $(cat "$SCRATCH/ratios")"
finish
