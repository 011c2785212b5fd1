#!/bin/sh
# cli-outputs.sh: what writing an output does to what is at its path (issue 8): devices,
# FIFOs and descriptors are written directly, symbolic links are followed, a file keeps
# its mode, owner and hard links; signals remove temporary files, the next run removes
# those a killed run left, and a signal stops a run promptly with status 128 + N.
. "${top_srcdir:-.}/tests/lib.sh"

command -v python3 >/dev/null || { echo "python3 is needed (./bootstrap installs it)"; exit 99; }
S="$SCRATCH"
FLY="$APOGEE fly --dt 0.05"

leftovers() { # the temporary files and folders in the scratch folder
	ls -a "$S" | grep '\.tmp-' || true
}

# --- devices: written directly, write errors reported, the node stays what it was
expect 1 "/dev/full: write failed: No space left on device" $FLY --csv /dev/full
[ "$(stat -c %F /dev/full)" = "character special file" ] || fail "--csv /dev/full replaced /dev/full"
if [ "$(id -u)" -eq 0 ] && mknod "$S/full" c 1 7 2>/dev/null; then
	# as root the old writer renamed a regular file over the node; a twin of /dev/full here
	expect 1 "full: write failed: No space left on device" $FLY --csv "$S/full"
	[ -c "$S/full" ] || fail "--csv onto a character device replaced it: $(stat -c %F "$S/full")"
fi
[ -z "$(leftovers)" ] || fail "a failed device write left $(leftovers)"

# a FIFO: the reader gets the CSV, the FIFO stays a FIFO
mkfifo "$S/fifo"
timeout 20 cat "$S/fifo" >"$S/from-fifo" &
reader=$!
expect 0 "" timeout 20 $FLY --csv "$S/fifo"
wait "$reader"
[ -p "$S/fifo" ] || fail "--csv onto a FIFO replaced it"
head -1 "$S/from-fifo" | grep -q '^time (s),altitude (m)' || fail "the FIFO's reader got no CSV"

# "-" and /dev/fd/1: this process's standard output, not a file named "-" or a rename
run $FLY --json --csv -
[ "$status" -eq 0 ] || fail "--csv -: status $status: $(cat "$S/err")"
head -1 "$S/out" | grep -q '^time (s),altitude (m)' || fail "--csv -: no CSV on stdout"
grep -q '"apogee_m"' "$S/out" || fail "--csv -: no JSON after the CSV"
[ -e ./- ] && { rm -f ./-; fail "--csv - wrote a file named '-'"; }
run $FLY --csv /dev/fd/1
[ "$status" -eq 0 ] || fail "--csv /dev/fd/1: status $status: $(cat "$S/err")"
head -1 "$S/out" | grep -q '^time (s),altitude (m)' || fail "--csv /dev/fd/1: no CSV on stdout"
grep -q 'Flight Data' "$S/out" || fail "--csv /dev/fd/1: no summary after the CSV"

# a folder is an error, and stays a folder
mkdir "$S/folder.csv"
expect 1 "folder.csv: is a folder" $FLY --csv "$S/folder.csv"
[ -d "$S/folder.csv" ] || fail "--csv onto a folder replaced it"

# --- symbolic links: followed, the target replaced, the link stays a link
echo old >"$S/target.csv"
ln -s target.csv "$S/link.csv"
expect 0 "" $FLY --csv "$S/link.csv"
[ -L "$S/link.csv" ] || fail "--csv onto a symbolic link replaced the link"
head -1 "$S/target.csv" | grep -q '^time (s)' || fail "--csv through a link did not write its target"
ln -s dangling-target.csv "$S/dangling.csv"
expect 0 "" $FLY --csv "$S/dangling.csv"
[ -L "$S/dangling.csv" ] && [ -s "$S/dangling-target.csv" ] || fail "a dangling link: its target was not created"
ln -s loop-b "$S/loop-a"
ln -s loop-a "$S/loop-b"
expect 1 "Too many levels of symbolic links" $FLY --csv "$S/loop-a"

# --- an existing file keeps its mode (and its owner, as root)
echo old >"$S/private.csv"
chmod 600 "$S/private.csv"
expect 0 "" $FLY --csv "$S/private.csv"
[ "$(stat -c %a "$S/private.csv")" = 600 ] || fail "a 0600 file became $(stat -c %a "$S/private.csv")"
if [ "$(id -u)" -eq 0 ] && chown nobody "$S/private.csv" 2>/dev/null; then
	expect 0 "" $FLY --csv "$S/private.csv"
	[ "$(stat -c %U:%a "$S/private.csv")" = nobody:600 ] ||
		fail "root replaced nobody's file as $(stat -c %U:%a "$S/private.csv")"
fi

# --- hard links: the file keeps its inode, so every name sees the new contents
echo old >"$S/linked.csv"
ln "$S/linked.csv" "$S/other-name.csv"
inode=$(stat -c %i "$S/linked.csv")
expect 0 "" $FLY --csv "$S/linked.csv"
[ "$(stat -c %i:%h "$S/linked.csv")" = "$inode:2" ] || fail "a hard-linked file got a new inode"
cmp -s "$S/linked.csv" "$S/other-name.csv" || fail "the other hard link kept the old contents"
head -1 "$S/other-name.csv" | grep -q '^time (s)' || fail "the other hard link has no CSV"
[ -z "$(leftovers)" ] || fail "leftovers: $(leftovers)"

# --- signals during a large --csv write: the temporary file goes, the old file stays
# (the trace at 5 ms is about 25 MB)
run_signalled() { # SIGNAL DELAY CMD...: prints "STATUS SECONDS" (status 128 + N when killed)
	python3 - "$@" <<'PY'
import signal, subprocess, sys, time
sig, delay = getattr(signal, sys.argv[1]), float(sys.argv[2])
def default():  # as an interactive shell starts a command (a script's background job ignores SIGINT)
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_DFL)
p = subprocess.Popen(sys.argv[3:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, preexec_fn=default)
time.sleep(delay)
t0 = time.monotonic()
p.send_signal(sig)
rc = p.wait()
print(128 - rc if rc < 0 else rc, "%.3f" % (time.monotonic() - t0))
PY
}
# SIGNAL FILE CMD...: as run_signalled, the signal sent as soon as FILE's temporary
# (FILE.tmp-PID-XXXXXX) exists: in the middle of the write (a fast writer finishes the
# 25 MB in a few tenths of a second, a fixed delay can miss it)
run_signalled_writing() {
	python3 - "$@" <<'PY'
import os, signal, subprocess, sys, time
sig, path = getattr(signal, sys.argv[1]), sys.argv[2]
d, base = os.path.split(path)
def default():
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_DFL)
p = subprocess.Popen(sys.argv[3:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, preexec_fn=default)
prefix = "%s.tmp-%d-" % (base, p.pid)
deadline = time.monotonic() + 20  # a loaded machine starts it late
while time.monotonic() < deadline and p.poll() is None and not any(n.startswith(prefix) for n in os.listdir(d or ".")):
    time.sleep(0.001)
t0 = time.monotonic()
p.send_signal(sig)
rc = p.wait()
print(128 - rc if rc < 0 else rc, "%.3f" % (time.monotonic() - t0))
PY
}
echo "keep me" >"$S/big.csv"
for sig in INT TERM; do
	set -- $(run_signalled_writing SIG$sig "$S/big.csv" $APOGEE fly --csv "$S/big.csv" --sample 0.005)
	want=$([ $sig = INT ] && echo 130 || echo 143)
	echo "fly --csv, SIG$sig while writing: status $1 after $2 s"
	[ "$1" = "$want" ] || fail "fly --csv, SIG$sig: status $1, expected $want"
	[ "$(cat "$S/big.csv")" = "keep me" ] || fail "fly --csv, SIG$sig: the previous file changed"
	[ -z "$(leftovers)" ] || fail "fly --csv, SIG$sig left $(leftovers)"
done

# --- the next run removes what a killed run left (its process is gone), not a live one's
$APOGEE fly --csv "$S/big.csv" --sample 0.005 >/dev/null 2>&1 &
pid=$!
# kill it once its temporary exists (up to 20 s: a loaded machine starts it late)
for i in $(seq 200); do
	ls -a "$S" | grep -q "^big\.csv\.tmp-$pid-......\$" && break
	sleep 0.1
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null
ls -a "$S" | grep -q "^big\.csv\.tmp-$pid-......\$" || fail "no leftover of the killed run: $(leftovers)"
dead=$(sh -c 'echo $$')
: >"$S/big.csv.tmp-$dead-AbCdEf"
: >"$S/big.csv.tmp-$$-AbCdEf" # this shell is alive
: >"$S/other.csv.tmp-$dead-AbCdEf" # another target's
expect 0 "" $FLY --csv "$S/big.csv"
[ "$(leftovers)" = "$(printf 'big.csv.tmp-%s-AbCdEf\nother.csv.tmp-%s-AbCdEf' $$ "$dead")" ] ||
	fail "after the next run: $(leftovers)"
rm -f "$S"/*.tmp-*

# --- an output onto one of the run's inputs: refused (exit 2), the input kept; through a
# hard link (the same inode) and a symbolic link too
cp "$top_srcdir/data/vehicles/pegasus-xl.ini" "$S/own.ini"
cp "$S/own.ini" "$S/own.orig"
ln "$S/own.ini" "$S/own-hard.csv"
ln -s own.ini "$S/own-sym.csv"
for out in own.ini own-hard.csv own-sym.csv; do
	expect 2 "$out: is the vehicle file this run reads" $FLY --vehicle "$S/own.ini" --csv "$S/$out"
done
expect 2 "own.ini: is the vehicle file this run reads" $APOGEE sweep --vehicle "$S/own.ini" --mr1 2:3:1 --csv "$S/own.ini"
expect 2 "own.ini: is the vehicle file this run reads" $APOGEE converge --vehicle "$S/own.ini" --dt 0.5 --csv "$S/own.ini"
expect 2 "orion-38.ini: is the motor file this run reads" $FLY --data-dir "$top_srcdir/data" \
	--csv "$top_srcdir/data/motors/orion-38.ini"
cmp -s "$S/own.ini" "$S/own.orig" || fail "an output replaced the vehicle file it was read from"
mkdir "$S/fx"
cp -R "$FIX/." "$S/fx/"
cp "$S/fx/small-report.ini" "$S/fx/small-report.orig"
expect 2 "small-report.ini: is the report definition this run reads" \
	$APOGEE report "$S/fx/small-report.ini" -o "$S/fx-out" --junit "$S/fx/small-report.ini" --quiet
cmp -s "$S/fx/small-report.ini" "$S/fx/small-report.orig" || fail "report --junit replaced its definition"
[ ! -e "$S/fx-out" ] || fail "a refused report wrote its folder"
rm -rf "$S/fx" "$S/own.ini" "$S/own.orig" "$S/own-hard.csv" "$S/own-sym.csv"

# --- report -o onto a symbolic link: the folder it leads to is replaced, the link stays
SMALL="$FIX/small-report.ini"
mkdir "$S/real-report"
ln -s real-report "$S/report-link"
expect 0 "" $APOGEE report "$SMALL" -o "$S/report-link" --quiet # an empty folder
echo old >"$S/real-report/summary.md"
expect 0 "" $APOGEE report "$SMALL" -o "$S/report-link" --quiet # an earlier report
[ -L "$S/report-link" ] || fail "report -o onto a link replaced the link"
[ -s "$S/real-report/index.html" ] && [ "$(cat "$S/real-report/summary.md")" != old ] ||
	fail "report -o onto a link did not replace the folder it leads to"

# --- report -o onto a folder that is not a report: refused before the studies, untouched
# (the report replaces its folder whole: -o ~ would have emptied the home folder)
mkdir "$S/precious"
echo keep >"$S/precious/keep.txt"
expect 2 "precious: a folder that is not an apogee report (it holds 'keep.txt', which a report does not write)" \
	$APOGEE report "$SMALL" -o "$S/precious" --quiet
[ "$(ls "$S/precious")" = keep.txt ] && [ "$(cat "$S/precious/keep.txt")" = keep ] ||
	fail "report -o onto a folder that is not a report changed it"
mkdir -p "$S/looks-like/data"
expect 2 "looks-like: a folder that is not an apogee report (it has no index.html)" \
	$APOGEE report "$SMALL" -o "$S/looks-like" --quiet
echo '<html>mine</html>' >"$S/looks-like/index.html"
expect 2 "looks-like: a folder that is not an apogee report (its index.html is not one apogee wrote)" \
	$APOGEE report "$SMALL" -o "$S/looks-like" --quiet
[ "$(cat "$S/looks-like/index.html")" = '<html>mine</html>' ] && [ -d "$S/looks-like/data" ] ||
	fail "report -o onto a folder with another index.html changed it"
echo file >"$S/a-file"
expect 2 "a-file: exists and is not a folder" $APOGEE report "$SMALL" -o "$S/a-file" --quiet
cp -R "$S/real-report" "$S/first-report"

# a killed report's hidden folder (a killed run's, a dead PID's) is removed by the next
# run; a live process's stays
$APOGEE report "$SMALL" -o "$S/report-link" --quiet >/dev/null 2>&1 &
pid=$!
# kill it once its temporary exists (up to 20 s: a loaded machine starts it late)
for i in $(seq 200); do
	ls -a "$S" | grep -q "^big\.csv\.tmp-$pid-......\$" && break
	sleep 0.1
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null
ls -a "$S" | grep -v "^\.real-report\.tmp-$pid-......\$" | grep -q '\.tmp-' &&
	fail "the killed report left $(leftovers)" # (it may have left nothing: killed in its studies)
mkdir -p "$S/.real-report.tmp-$dead-AbCdEf/figures" "$S/.real-report.tmp-$$-AbCdEf"
: >"$S/.real-report.tmp-$dead-AbCdEf/figures/x.png"
expect 0 "" $APOGEE report "$SMALL" -o "$S/report-link" --quiet
[ "$(leftovers)" = ".real-report.tmp-$$-AbCdEf" ] || fail "after the next report: $(leftovers)"
rmdir "$S/.real-report.tmp-$$-AbCdEf"

# --- a signal stops a run: status 128 + N, measured from the signal to the exit, nothing
# left behind, the previous report intact. The goal is 100 ms (the studies check the flag
# between flights and every 4096 steps inside one; measured 2 to 34 ms); the bound asserted
# is 2 s, generous for a loaded machine yet shorter than any of these runs would take to
# finish, so it catches a signal ignored until a long run ends; the times are printed.
prompt() { # LABEL WANT-STATUS SIGNAL DELAY CMD...
	label=$1 want=$2
	shift 2
	set -- $(run_signalled "$@")
	echo "$label: status $1, exit $2 s after the signal"
	[ "$1" = "$want" ] || fail "$label: status $1, expected $want"
	python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 2 else 1)" "$2" ||
		fail "$label: exit $2 s after the signal"
}
# (at --dt 0.0005 s: the small report alone now ends within 0.3 s on a quiet machine)
prompt "report, SIGINT 0.3 s in" 130 SIGINT 0.3 $APOGEE report "$SMALL" -o "$S/report-link" --quiet --dt 0.0005
prompt "report, SIGTERM 0.3 s in" 143 SIGTERM 0.3 $APOGEE report "$SMALL" -o "$S/report-link" --quiet --dt 0.0005
diff -r "$S/first-report" "$S/real-report" >/dev/null || fail "an interrupted report changed the previous one"
[ -z "$(leftovers)" ] || fail "an interrupted report left $(leftovers)"
# (21,750 flights: some 3 s even batched, 16 at a time at about 160 us a flight)
prompt "sweep, SIGINT 0.3 s in" 130 SIGINT 0.3 $APOGEE sweep --mr1 half:max:0.1 --mr2 half:max:0.1 --mr3 half:max:1 \
	--quiet --yes --threads 1
# (each of these runs for a second or more (fly: 60 M steps at dt 2e-5 s), so the signal
# comes while it simulates)
prompt "converge, SIGINT 0.3 s in" 130 SIGINT 0.3 $APOGEE converge --dt 0.00005,0.00002
prompt "fly, SIGTERM 0.3 s in" 143 SIGTERM 0.3 $APOGEE fly --dt 0.00002

# a second signal stops at once, whatever the running code checks: a sweep of 4484
# flights (at dt 0.001 s, some 15 s), SIGINT at 0.3 s and again at 0.6 s; and a SIGINT ignored when the
# program starts (a script's background job) stays ignored, SIGTERM still works
python3 - $APOGEE <<'PY' || fail "a second SIGINT, or an ignored SIGINT"
import signal, subprocess, sys, time
def start(ignore_int):
    def pre():
        signal.signal(signal.SIGINT, signal.SIG_IGN if ignore_int else signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
    # at dt 0.001 s: some 15 s of flying even batched (at the default dt the sweep now ends
    # within a second, before the signals come)
    return subprocess.Popen([sys.argv[1], "sweep", "--mr1", "half:max:0.1", "--mr2", "half:max:0.1",
                             "--dt", "0.001", "--quiet", "--yes", "--threads", "1"], stdout=subprocess.DEVNULL,
                            preexec_fn=pre)
ok = True
p = start(False)
time.sleep(0.3); p.send_signal(signal.SIGINT)
time.sleep(0.3); t0 = time.monotonic(); p.send_signal(signal.SIGINT)
try:
    rc = p.wait(timeout=10)
except subprocess.TimeoutExpired:
    p.kill(); rc = p.wait()
print("sweep, SIGINT twice: status %d, exit %.3f s after the second" % (128 - rc if rc < 0 else rc, time.monotonic() - t0))
ok &= rc == -signal.SIGINT and time.monotonic() - t0 < 2
p = start(True)
time.sleep(0.3); p.send_signal(signal.SIGINT); time.sleep(0.5)
ok &= p.poll() is None
p.send_signal(signal.SIGTERM)
time.sleep(0.3); p.send_signal(signal.SIGTERM)  # (once the studies check the flag, the first stops it)
try:
    rc = p.wait(timeout=10)
except subprocess.TimeoutExpired:
    p.kill(); rc = p.wait()
print("sweep, SIGINT ignored at start: still running after SIGINT, then status %d on SIGTERM" % (128 - rc if rc < 0 else rc))
ok &= rc == -signal.SIGTERM
sys.exit(0 if ok else 1)
PY

finish
