#!/usr/bin/env bash
# Runs every row of a bad-input table against the rkse binary.
# Columns (tab-separated): name, arguments (shell words; @IN@ and @OUT@ are replaced by files in the
# work folder), stdin/input file content (\n for newlines, - for none), expected exit code,
# a fixed string the single stderr line must contain.
# Checks: the exit code, that stderr is exactly one line containing the string, and that no
# output file (@OUT@ or a temporary of it) is left behind.
set -u
rkse=$1 table=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
pass=0 fail=0
while IFS= read -r line; do
  # tab is an IFS whitespace character (runs of it would merge empty fields): split on \x1f
  IFS=$'\x1f' read -r name args input code expect <<< "${line//$'\t'/$'\x1f'}"
  [[ -z "$name" || "$name" == \#* ]] && continue
  in="$work/$name.csv" out="$work/$name.out.csv"
  if [[ "$input" != "-" ]]; then printf '%b' "$input" > "$in"; else : > "$in"; fi
  args=${args//@IN@/$in}
  args=${args//@OUT@/$out}
  eval "set -- $args"
  "$rkse" "$@" < "$in" > "$work/$name.stdout" 2> "$work/$name.stderr"
  rc=$?
  lines=$(wc -l < "$work/$name.stderr")
  problems=""
  [[ "$rc" == "$code" ]] || problems+=" exit $rc (expected $code);"
  if [[ "$code" != 0 ]]; then
    [[ "$lines" == 1 ]] || problems+=" stderr has $lines lines;"
    grep -qF -- "$expect" "$work/$name.stderr" || problems+=" stderr lacks '$expect';"
    ls "$work" | grep -q "^$name.out.csv" && problems+=" output file left behind;"
  fi
  if [[ -n "$problems" ]]; then
    fail=$((fail + 1))
    echo "FAIL $name:$problems"
    sed 's/^/    stderr: /' "$work/$name.stderr" | head -3
  else
    pass=$((pass + 1))
  fi
done < "$table"
echo "$pass passed, $fail failed"
[[ $fail == 0 ]]
