#!/bin/sh
# SIGINT stops `exosim run` cleanly (docs/config.md, "exosim run"):
#
#   sigint.sh EXOSIM CONFIG WORKDIR
#
# Starts a run that cannot finish (run/long.yaml: t_end = 1e9 s) in the background, waits
# until it has written rows (its temporary file is non-empty) and half a second more,
# sends SIGINT and checks: exit code 130; the output renamed into place with complete rows
# only (every line has the header's number of cells, the file ends with a newline) and
# more than the header; the summary says "stopped"; no temporary file left.
set -u
exosim=$1 config=$2 work=$3
fail() { echo "sigint.sh: $*" >&2; exit 1; }

rm -rf "$work" && mkdir -p "$work" || fail "cannot create $work"
out=$work/out.csv summary=$work/summary.json
# --max-output none: the run is endless by design (its warnings, on stderr, are expected).
"$exosim" run "$config" -o "$out" --summary "$summary" --max-output none 2>"$work/stderr" &
pid=$!

# Wait (up to 30 s) for rows in the temporary file .out.csv.XXXXXX: the run has started.
i=0
while :; do
  tmp=$(find "$work" -maxdepth 1 -name '.out.csv.*' -size +0 2>/dev/null | head -n 1)
  [ -n "$tmp" ] && break
  kill -0 "$pid" 2>/dev/null || fail "exosim ended before it was interrupted: $(cat "$work/stderr")"
  i=$((i + 1))
  [ "$i" -gt 300 ] && { kill -KILL "$pid"; fail "no rows after 30 s"; }
  sleep 0.1
done
sleep 0.5
kill -0 "$pid" 2>/dev/null || fail "exosim ended before it was interrupted: $(cat "$work/stderr")"
[ -e "$out" ] && fail "$out exists before the run ended (it must appear only when complete)"
kill -INT "$pid"
wait "$pid"
rc=$?

[ "$rc" -eq 130 ] || fail "exit code $rc, expected 130; stderr: $(cat "$work/stderr")"
grep -q "interrupted by SIGINT at t = " "$work/stderr" || fail "stderr: $(cat "$work/stderr")"
[ -f "$out" ] || fail "$out was not renamed into place"
[ -z "$(find "$work" -maxdepth 1 -name '.*' ! -name . -print)" ] || fail "temporary files left: $(ls -a "$work")"
[ "$(tail -c 1 "$out" | od -An -c | tr -d ' ')" = '\n' ] || fail "$out does not end with a newline (a torn row)"
awk -F, 'NR == 1 { n = NF; next } NF != n { printf "line %d has %d cells, expected %d\n", NR, NF, n; bad = 1 }
         END { if (NR < 3) { print "fewer than 2 rows"; bad = 1 } exit bad }' "$out" ||
  fail "$out has incomplete rows"
grep -q '"status": "stopped"' "$summary" || fail "summary: $(cat "$summary")"
rows=$(($(wc -l <"$out") - 1))
grep -q "\"rows\": $rows," "$summary" || fail "the summary's row count is not the CSV's ($rows)"
echo "sigint.sh: stopped after $rows rows, exit 130"
