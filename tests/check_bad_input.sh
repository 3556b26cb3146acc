#!/usr/bin/env bash
# Bad input to a case binary: each flag set must give exit code 2, exactly one line on
# stderr naming the flag, and write no output file. A set written "FLAGS ==> TEXT" is
# questionable but runnable input: exit code 0, and TEXT (a warning) on stderr.
# usage: check_bad_input.sh BINARY "FLAGS --> EXPECTED-FLAG-NAME" "FLAGS ==> TEXT" ...
set -u
bin=$1; shift
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
fails=0
for spec in "$@"; do
  if [[ $spec == *" ==> "* ]]; then want=0; flags=${spec% ==>*}; expect=${spec##*==> }
  else want=2; flags=${spec% -->*}; expect=${spec##*--> }; fi
  # shellcheck disable=SC2086
  (cd "$dir" && "$bin" $flags --out "$dir/out.h5" --quiet >/dev/null 2>"$dir/err")
  rc=$?
  lines=$(wc -l <"$dir/err")
  if [ "$rc" != "$want" ] || ! grep -q -- "$expect" "$dir/err" ||
     { [ "$want" = 2 ] && { [ "$lines" != 1 ] || [ -e "$dir/out.h5" ]; }; }; then
    echo "FAIL: '$flags' -> rc=$rc, $lines line(s): $(cat "$dir/err")"; fails=$((fails + 1))
  fi
  rm -f "$dir/out.h5" "$dir/out.xmf"
done
# And an unwritable output path.
"$bin" --out /nonexistent-dir/x.h5 --quiet >/dev/null 2>"$dir/err"
rc=$?
if [ "$rc" != 2 ] || ! grep -q -- "--out" "$dir/err"; then echo "FAIL: unwritable --out -> rc=$rc"; fails=$((fails + 1)); fi
total=$(($# + 1))
echo "$((total - fails)) passed, $fails failed"
[ "$fails" = 0 ]
