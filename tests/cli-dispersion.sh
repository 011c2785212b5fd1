#!/bin/sh
# cli-dispersion.sh: `apogee dispersion` and `apogee merge` end to end: the same bytes on
# 1 and 2 threads, from 4 shards merged, and from a run resumed after a kill (a partial
# last line); no spread is the nominal flight; failed samples are recorded; the planner's
# sample sizes (closed forms); merge refuses mixed, missing and duplicate shards; errors
# name the file and line.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed to check the JSON output"; exit 99; }

D="$SCRATCH"
SMALL="$FIX/dispersion-small.ini"

# same_run A B: the two folders hold the same files, byte for byte: samples.jsonl,
# summary.json, definition.json, sensitivity.json, dispersion.html and its figures
same_run() {
	for f in samples.jsonl summary.json definition.json sensitivity.json dispersion.html; do
		[ -s "$1/$f" ] || fail "$1/$f is missing"
	done
	diff -r "$1" "$2" >"$SCRATCH/diff" 2>&1 || fail "$1 and $2 differ: $(head -c 600 "$SCRATCH/diff")"
}

# --- help
expect 0 "" "$APOGEE" dispersion --help
out_has "Usage: apogee dispersion DEF.ini -o DIR"
out_has "--shard K/N"
expect 0 "" "$APOGEE" merge --help
out_has "Usage: apogee merge DIR... -o DIR"
expect 0 "" "$APOGEE" --help
out_has "  dispersion "
out_has "  merge "

# --- one run: the files, the table, the rate on stderr
expect 0 "samples/s" "$APOGEE" dispersion "$SMALL" -o "$D/one" --threads 1
out_has "Dispersion: 40 samples (0 failed), seed 18446744073709551615"
out_has " apogee_m "
out_has "threshold high (apogee_m >= 1140000)"
python3 - "$D/one" <<'EOF' || fail "samples.jsonl / summary.json content"
import json, sys
d = sys.argv[1]
lines = open(d + "/samples.jsonl").read().splitlines()
assert len(lines) == 40
rows = [json.loads(l) for l in lines]
assert [r["sample"] for r in rows] == list(range(40))
assert set(rows[0]["outputs"]) == {"apogee_m", "t_apogee_s", "q_max_ascent_pa", "accel_max_ascent_g0", "t_impact_s"}
assert list(rows[0]["inputs"])[0] == "stage1.thrust_scale" and len(rows[0]["inputs"]) == 7
s = json.load(open(d + "/summary.json"))
assert s["definition"]["samples"] == 40 and s["definition"]["seed"] == 18446744073709551615
assert s["definition"]["method"] == "dopri5" and s["definition"]["rtol"] == 1e-8
assert s["samples"] == 40 and s["failed"]["count"] == 0
a = sorted(r["outputs"]["apogee_m"] for r in rows)
o = s["outputs"]["apogee_m"]
# type 7 percentiles, computed here from the lines
def q(p):
    h = (len(a) - 1) * p; i = int(h)
    return a[i] + (h - i) * (a[min(i + 1, len(a) - 1)] - a[i])
for k, p in (("p5", 0.05), ("p50", 0.5), ("p95", 0.95)):
    assert abs(o["percentiles"][k]["value"] - q(p)) <= 1e-9 * a[-1], (k, o["percentiles"][k], q(p))
    assert o["percentiles"][k]["ci95_lo"] <= o["percentiles"][k]["value"] <= o["percentiles"][k]["ci95_hi"]
assert abs(o["mean"] - sum(a) / 40) < 1e-6 and o["min"] == a[0] and o["max"] == a[-1]
assert o["wilks95"]["p5_lower"] is None  # 40 < 59 samples: no bound
t = s["thresholds"]["high"]
assert t["meet"] == sum(1 for x in a if x >= 1.14e6) and t["n"] == 40
assert t["wilson95_lo"] <= t["p"] <= t["wilson95_hi"] and t["clopper_pearson95_lo"] <= t["p"]
EOF

# --- 1 and 2 threads: the same bytes
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/two" --threads 2 --quiet
[ -s "$SCRATCH/err" ] && fail "--quiet printed on stderr: $(cat "$SCRATCH/err")"
same_run "$D/one" "$D/two"

# --- 4 shards merged (given in any order): the same bytes as one run
for k in 1 2 3 4; do
	expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/shard$k" --shard "$k/4" --quiet
done
[ "$(wc -l <"$D/shard2/samples.jsonl")" -eq 10 ] || fail "shard 2/4 of 40 samples is not 10 lines"
head -n 1 "$D/shard2/samples.jsonl" | grep -q '^{"sample": 1, ' || fail "shard 2/4 does not start at sample 1"
expect 0 "" "$APOGEE" merge "$D/shard3" "$D/shard1" "$D/shard4" "$D/shard2" -o "$D/merged"
[ -s "$SCRATCH/err" ] && fail "merge printed on stderr: $(cat "$SCRATCH/err")"
same_run "$D/one" "$D/merged"
# ... a merge told another model than the shards' (another payload) cannot fly their
# nominal flight and tornado: it says so and writes the rest (the same samples and summary)
expect 0 "not the one the shards were flown with" "$APOGEE" merge "$D/shard1" "$D/shard2" "$D/shard3" "$D/shard4" \
	-o "$D/merged-other" --payload 2500
cmp -s "$D/one/summary.json" "$D/merged-other/summary.json" || fail "a merge on another vehicle changed summary.json"
[ -e "$D/merged-other/sensitivity.json" ] && fail "a merge without the shards' model wrote sensitivity.json"
# ... nor leaves an earlier run's there (it would describe another run beside this summary)
cp -R "$D/one" "$D/merged-over"
[ -e "$D/merged-over/sensitivity.json" ] || fail "the whole run wrote no sensitivity.json to start from"
expect 0 "not the one the shards were flown with" "$APOGEE" merge "$D/shard1" "$D/shard2" "$D/shard3" "$D/shard4" \
	-o "$D/merged-over" --payload 2500
[ -e "$D/merged-over/sensitivity.json" ] && fail "a merge without the shards' model left the earlier sensitivity.json"

# --- a killed run (samples.jsonl cut mid-line, no summary) resumed: the same bytes
mkdir -p "$D/resumed"
cp "$D/one/definition.json" "$D/resumed/"
head -c 9000 "$D/one/samples.jsonl" >"$D/resumed/samples.jsonl"
tail -c 1 "$D/resumed/samples.jsonl" | od -c | grep -q '\\n' && fail "the cut fell on a line's end"
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/resumed" --resume --threads 2
same_run "$D/one" "$D/resumed"
# ... and a shard resumed, then merged
head -c 3000 "$D/shard3/samples.jsonl" >"$D/shard3/samples.jsonl.part"
rm "$D/shard3/samples.jsonl" "$D/shard3/summary.json"
expect 2 "an unfinished shard" "$APOGEE" merge "$D/shard1" "$D/shard2" "$D/shard3" "$D/shard4" -o "$D/merged2"
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/shard3" --shard 3/4 --resume --quiet
expect 0 "" "$APOGEE" merge "$D/shard1" "$D/shard2" "$D/shard3" "$D/shard4" -o "$D/merged2"
same_run "$D/one" "$D/merged2"
# resuming with another shard or definition is refused
expect 2 "not sample 1 of this definition and shard" "$APOGEE" dispersion "$SMALL" -o "$D/shard3" --shard 2/4 --resume
expect 2 "another definition" "$APOGEE" dispersion "$FIX/dispersion-other-seed.ini" -o "$D/one" --resume
[ -s "$D/shard3/samples.jsonl" ] && [ ! -e "$D/shard3/samples.jsonl.part" ] || fail "a refused --resume moved the samples"
same_run "$D/one" "$D/merged2"
# a sample line whose output is not a finite JSON number (1e400, NaN): refused, naming
# the line, by --resume and by merge (read as inf or NaN, it made the mean inf)
for bad in 1e400 NaN; do
	rm -rf "$D/badline" && cp -R "$D/one" "$D/badline" && rm "$D/badline/summary.json"
	sed "2s/\"apogee_m\": [-0-9.e+]*/\"apogee_m\": $bad/" "$D/one/samples.jsonl" >"$D/badline/samples.jsonl"
	grep -q "\"apogee_m\": $bad" "$D/badline/samples.jsonl" || fail "the test's edit did not put $bad in line 2"
	expect 2 "samples.jsonl:2: not sample 1 of this definition" "$APOGEE" dispersion "$SMALL" -o "$D/badline" --resume
	rm -rf "$D/badshards" && mkdir "$D/badshards"
	for k in 1 2 3 4; do cp -R "$D/shard$k" "$D/badshards/s$k"; done
	sed "2s/\"apogee_m\": [-0-9.e+]*/\"apogee_m\": $bad/" "$D/shard1/samples.jsonl" >"$D/badshards/s1/samples.jsonl"
	expect 2 "s1/samples.jsonl:2: not sample 4" "$APOGEE" merge "$D/badshards/s1" "$D/badshards/s2" \
		"$D/badshards/s3" "$D/badshards/s4" -o "$D/badmerged"
done

# ... and a run stopped by SIGTERM midway (exit 143, the complete lines kept in
# samples.jsonl.part), then resumed: the same bytes as a whole run
LONG="$FIX/dispersion-long.ini"
expect 0 "" "$APOGEE" dispersion "$LONG" -o "$D/long" --threads 2 --quiet
"$APOGEE" dispersion "$LONG" -o "$D/long-stopped" --threads 2 --quiet >/dev/null 2>"$D/long.err" &
pid=$!
sleep 0.5
kill -TERM "$pid" 2>/dev/null
wait "$pid"
st=$?
if [ "$st" -eq 143 ]; then
	# stopped while flying: complete lines in .part (or, stopped while writing the summary,
	# a complete samples.jsonl and no summary)
	if [ -e "$D/long-stopped/samples.jsonl.part" ]; then
		[ -z "$(tail -c 1 "$D/long-stopped/samples.jsonl.part")" ] || fail "a stopped run left a partial line"
	else
		[ -e "$D/long-stopped/summary.json" ] && fail "a stopped run wrote its summary"
	fi
else
	[ "$st" -eq 0 ] || fail "the run to be stopped exited $st: $(cat "$D/long.err")"
	echo "note: the run finished before SIGTERM; its resume is checked all the same"
fi
expect 0 "" "$APOGEE" dispersion "$LONG" -o "$D/long-stopped" --threads 1 --resume --quiet
same_run "$D/long" "$D/long-stopped"

# --- beyond the samples a summary keeps in memory (made 16 here, so that 40 samples
# spill to temporary files): the same bytes on 1 and 2 threads, from 4 shards merged
# and resumed; the order statistics exactly those of the samples (python sorts them
# here), the intervals from the exact bootstrap (said in summary.json), and no
# temporary file left behind
APOGEE_DISP_MEM_SAMPLES=16
export APOGEE_DISP_MEM_SAMPLES
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/sp1" --threads 1 --quiet
cp "$SCRATCH/out" "$D/sp1.txt"
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/sp2" --threads 2 --quiet
cmp -s "$D/sp1.txt" "$SCRATCH/out" || fail "spilled: the table differs on 2 threads"
same_run "$D/sp1" "$D/sp2"
for k in 1 2 3 4; do
	expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/spshard$k" --shard "$k/4" --quiet
done
expect 0 "" "$APOGEE" merge "$D/spshard2" "$D/spshard4" "$D/spshard1" "$D/spshard3" -o "$D/spmerged"
cmp -s "$D/sp1.txt" "$SCRATCH/out" || fail "spilled: the merge's table differs"
same_run "$D/sp1" "$D/spmerged"
mkdir -p "$D/spresumed"
cp "$D/sp1/definition.json" "$D/spresumed/"
head -c 7000 "$D/sp1/samples.jsonl" >"$D/spresumed/samples.jsonl"
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/spresumed" --resume --threads 2 --quiet
same_run "$D/sp1" "$D/spresumed"
ls -A "$D/sp1" "$D/spmerged" "$D/spresumed" | grep -q spill && fail "a spill file was left behind"
unset APOGEE_DISP_MEM_SAMPLES
python3 - "$D/sp1" "$D/one" <<'EOF' || fail "the spilled summary"
import json, sys
from math import comb
sp = json.load(open(sys.argv[1] + "/summary.json"))
mem = json.load(open(sys.argv[2] + "/summary.json"))
assert sp["bootstrap_resamples"] == 0 and sp["bootstrap_method"].startswith("exact")
assert "bootstrap_method" not in mem and mem["bootstrap_resamples"] == 1000
rows = [json.loads(l) for l in open(sys.argv[1] + "/samples.jsonl")]
def q7(a, p):
    h = (len(a) - 1) * p; i = int(h)
    return a[i] if i + 1 >= len(a) else a[i] + (h - i) * (a[i + 1] - a[i])
def binom_ge(n, p, r):  # P(Binomial(n, p) >= r), summed term by term
    return sum(comb(n, k) * p ** k * (1 - p) ** (n - k) for k in range(r, n + 1))
for name, o in sp["outputs"].items():
    a = sorted(r["outputs"][name] for r in rows)
    n = len(a)
    assert o["n"] == n and o["min"] == a[0] and o["max"] == a[-1]
    assert abs(o["mean"] - sum(a) / n) <= 1e-12 * abs(a[-1])
    for k, p in (("p1", .01), ("p5", .05), ("p50", .5), ("p95", .95), ("p99", .99)):
        v = o["percentiles"][k]
        # a sort's order statistics and type 7's arithmetic: the in-memory run's, to the bit
        assert v["value"] == mem["outputs"][name]["percentiles"][k]["value"], (name, k)
        assert abs(v["value"] - q7(a, p)) <= 1e-12 * abs(a[-1]), (name, k)
        # the interval: the 2.5 % and 97.5 % points of the exact bootstrap distribution of
        # the order statistic nearest the percentile, x_(r): the smallest i with
        # P(Binomial(n, i/n) >= r) at least 0.025 (0.975)
        h = (n - 1) * p
        r = int(h) + (2 if h - int(h) >= 0.5 else 1)
        lo = min(i for i in range(1, n + 1) if i == n or binom_ge(n, i / n, r) >= 0.025)
        hi = min(i for i in range(1, n + 1) if i == n or binom_ge(n, i / n, r) >= 0.975)
        assert (v["ci95_lo"], v["ci95_hi"]) == (a[lo - 1], a[hi - 1]), (name, k, v, a[lo - 1], a[hi - 1])
    assert o["wilks95"] == mem["outputs"][name]["wilks95"]
s1 = json.load(open(sys.argv[1] + "/sensitivity.json"))["outputs"]
s2 = json.load(open(sys.argv[2] + "/sensitivity.json"))["outputs"]
for name in s1:
    assert abs(s1[name]["r2"] - s2[name]["r2"]) < 1e-9
    for i in s1[name]["src"]:
        assert abs(s1[name]["src"][i] - s2[name]["src"][i]) < 1e-9, (name, i)
EOF
grep -q "exact bootstrap distribution" "$D/sp1/dispersion.html" || fail "the spilled page does not say how its intervals came"
grep -q "Drawn from the first 16 of the 40 samples" "$D/sp1/dispersion.html" || fail "the spilled page's captions"

# --- a stopping rule: stop = P50 apogee_m 5000 stops at the first check count (100, 200,
# 500, ...) at which the P50's 95 % interval over the samples so far is narrower than
# 5000 m. Runs of exactly 100, 200 and 500 samples (the rule removed) give those widths:
# the stopped run must end at the first count where theirs is below 5000, and equal
# that run's samples and numbers; the same on 2 threads and resumed.
STOP="$FIX/dispersion-stop.ini"
for n in 100 200 500; do
	sed "/^stop/d; s/^samples = .*/samples = $n/" "$STOP" >"$D/nostop$n.ini"
	expect 0 "" "$APOGEE" dispersion "$D/nostop$n.ini" -o "$D/nostop$n" --quiet
done
expect 0 "" "$APOGEE" dispersion "$STOP" -o "$D/stop1" --threads 1 --quiet
out_has "stopped at 500 of 1000 samples (stop = P50 apogee_m 5000)"
python3 - "$D" <<'EOF' || fail "the stopping rule"
import json, sys
d = sys.argv[1]
def width(run):
    p = json.load(open("%s/%s/summary.json" % (d, run)))["outputs"]["apogee_m"]["percentiles"]["p50"]
    return p["ci95_hi"] - p["ci95_lo"]
want = next(n for n in (100, 200, 500) if width("nostop%d" % n) < 5000)
s = json.load(open(d + "/stop1/summary.json"))
assert s["stop"] == {"rule": "P50 apogee_m 5000", "stopped_at": want}, (s["stop"], want)
r = json.load(open("%s/nostop%d/summary.json" % (d, want)))
for k in ("samples", "outputs", "thresholds", "failed"):
    assert s[k] == r[k], k
assert open(d + "/stop1/samples.jsonl").read() == open("%s/nostop%d/samples.jsonl" % (d, want)).read()
assert s["definition"]["stop"] == "P50 apogee_m 5000" and s["definition"]["samples"] == 1000
EOF
expect 0 "" "$APOGEE" dispersion "$STOP" -o "$D/stop2" --threads 2 --quiet
same_run "$D/stop1" "$D/stop2"
mkdir -p "$D/stop3"
cp "$D/stop1/definition.json" "$D/stop3/"
head -c 20000 "$D/stop1/samples.jsonl" >"$D/stop3/samples.jsonl"
expect 0 "" "$APOGEE" dispersion "$STOP" -o "$D/stop3" --resume --quiet
same_run "$D/stop1" "$D/stop3"
expect 2 "dispersion-stop.ini:9: stop: a stopping rule needs the whole run" \
	"$APOGEE" dispersion "$STOP" -o "$D/x" --shard 1/2
expect 2 "dispersion-bad-stop.ini:5: stop: 'P7 apogee_m 5' is not PERCENTILE OUTPUT WIDTH" \
	"$APOGEE" dispersion "$FIX/dispersion-bad-stop.ini" -o "$D/x"

# --- merge refuses what does not belong together
expect 0 "" "$APOGEE" dispersion "$FIX/dispersion-other-seed.ini" -o "$D/other1" --shard 1/4 --quiet
expect 2 "runs of different definitions" "$APOGEE" merge "$D/other1" "$D/shard2" "$D/shard3" "$D/shard4" -o "$D/bad"
expect 2 "shard 2/4 is missing (3 of 4 shards given)" "$APOGEE" merge "$D/shard1" "$D/shard3" "$D/shard4" -o "$D/bad"
expect 2 "shard 3/4 given twice" "$APOGEE" merge "$D/shard1" "$D/shard3" "$D/shard3" "$D/shard4" -o "$D/bad"
expect 2 "have the same N" "$APOGEE" merge "$D/one" "$D/shard1" -o "$D/bad"
expect 2 "definition.json" "$APOGEE" merge "$D/nowhere" -o "$D/bad"
[ -e "$D/bad/samples.jsonl" ] && fail "a refused merge wrote samples.jsonl"

# --- no spread: every sample is the nominal flight, to the bit (apogee fly's own number)
expect 0 "" "$APOGEE" fly --method dopri5 --json
cp "$SCRATCH/out" "$D/nominal.json"
expect 0 "" "$APOGEE" dispersion "$FIX/dispersion-none.ini" -o "$D/none" --quiet
python3 - "$D/none" "$D/nominal.json" <<'EOF' || fail "no spread is not the nominal flight"
import json, sys
nom = json.load(open(sys.argv[2]))
rows = [json.loads(l) for l in open(sys.argv[1] + "/samples.jsonl")]
assert len(rows) == 5 and all(r["inputs"] == {} for r in rows)
assert all(r["outputs"]["apogee_m"] == nom["apogee_m"] for r in rows), (rows[0], nom["apogee_m"])
assert all(r["outputs"]["t_impact_s"] == nom["t_impact_s"] for r in rows)
s = json.load(open(sys.argv[1] + "/summary.json"))
o = s["outputs"]["apogee_m"]
assert o["sd"] == 0 and o["percentiles"]["p5"]["value"] == nom["apogee_m"] == o["min"] == o["max"]
EOF

# --- a failed sample is recorded, not fatal
expect 0 "" "$APOGEE" dispersion "$FIX/dispersion-fail.ini" -o "$D/fail" --quiet
out_has "Dispersion: 3 samples (3 failed)"
python3 - "$D/fail" <<'EOF' || fail "failed samples"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1] + "/samples.jsonl")]
assert all("error" in r and "outputs" not in r and r["inputs"]["payload_kg"] < 0 for r in rows)
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["failed"] == {"count": 3, "reasons": {"input out of range: payload_kg": 3}}
assert s["outputs"]["apogee_m"]["n"] == 0 and s["outputs"]["apogee_m"]["mean"] is None
EOF

# --- the planner: Wilks n = ceil(ln 0.05 / ln 0.95) = 59 and ceil(ln 0.05 / ln 0.99) = 299;
# a proportion to +-1 % and +-0.5 % at 95 %: 1.96^2 / 4 / w^2 = 9604 and 38415 (p = 0.5)
expect 0 "" "$APOGEE" dispersion "$SMALL" --plan
out_has "P5 or P95 (the sample's extreme):  59"
out_has "P1 or P99 (the sample's extreme):  299"
out_has "threshold high (apogee_m >= 1140000), its probability to +-1 %: 9604, to +-0.5 %: 38415"
out_has "The definition asks for 40 samples."

# --- misuse and bad definitions: exit 2, file and line named
expect 2 "no output folder" "$APOGEE" dispersion "$SMALL"
expect 2 "no definition file" "$APOGEE" dispersion -o "$D/x"
expect 2 "--shard: '5/4'" "$APOGEE" dispersion "$SMALL" -o "$D/x" --shard 5/4
expect 2 "--shard: '0/4'" "$APOGEE" dispersion "$SMALL" -o "$D/x" --shard 0/4
expect 2 "--threads" "$APOGEE" dispersion "$SMALL" -o "$D/x" --threads 0
expect 2 "no output folder" "$APOGEE" merge "$D/one"
expect 2 "dispersion-bad-input.ini:5: input 'stage4.thrust_scale'" \
	"$APOGEE" dispersion "$FIX/dispersion-bad-input.ini" -o "$D/x"
expect 2 "dispersion-bad-dist.ini:5: cd_scale: distribution 'normal -0.1'" \
	"$APOGEE" dispersion "$FIX/dispersion-bad-dist.ini" -o "$D/x"
expect 2 "dispersion-bad-threshold.ini:5: threshold.high: '=>' is not a comparison" \
	"$APOGEE" dispersion "$FIX/dispersion-bad-threshold.ini" -o "$D/x"
expect 2 "dispersion-no-seed.ini: no 'seed = S'" "$APOGEE" dispersion "$FIX/dispersion-no-seed.ini" -o "$D/x"
expect 2 "bad-key.ini:3: unknown section [vehicle]" "$APOGEE" dispersion "$FIX/bad-key.ini" -o "$D/x"
[ -e "$D/x" ] && fail "a refused definition made its output folder"

# --- a factor written where a _scale's deviation belongs: flown as written, with a warning
# naming the line and the factors (1 + 0.9 and 1 + 1.1 by hand); none for deviations or
# with --quiet
sed 's/^cd_scale = .*/cd_scale = uniform 0.9 1.1/' "$SMALL" >"$D/factor.ini"
expect 0 "factor.ini:11: warning: cd_scale = uniform 0.9 1.1 draws factors 1.9 to 2.1" \
	"$APOGEE" dispersion "$D/factor.ini" -o "$D/factor" --threads 1
expect 0 "" "$APOGEE" dispersion "$SMALL" -o "$D/nowarn" --threads 1
grep -q "warning" "$SCRATCH/err" && fail "a deviation warned: $(cat "$SCRATCH/err")"
expect 0 "" "$APOGEE" dispersion "$D/factor.ini" -o "$D/factor-q" --threads 1 --quiet
[ -s "$SCRATCH/err" ] && fail "--quiet printed: $(cat "$SCRATCH/err")"

# --- an output folder that cannot be made: exit 1
expect 1 "cannot make the output folder" "$APOGEE" dispersion "$SMALL" -o "$D/none/summary.json/x" --quiet

finish
