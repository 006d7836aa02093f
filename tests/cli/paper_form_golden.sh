#!/usr/bin/env bash
# In the paper form (rkse design --discrete-form paper; rkse replay --estimator sse_paper / rkse_paper), rkse's outputs are byte for byte those of the release before the
# current form existed (commit 693836b): golden/paper_form.sha256 holds their checksums, made by
# that build on golden/log20k.csv (a 20 kHz log: 3 Hz 2 mm + 40 Hz 100 um sine, 10 um encoder).
# The emitted C header gained fields (k1, k2, form, transition); every line the old one had must
# still be there, in the same order, with the same literal.
set -u
rkse=$1 golden=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
P="--discrete-form paper"
R="--initial-v-mps 0"  # the old start (the replay may estimate the initial velocity otherwise)
"$rkse" design $P > design.txt
"$rkse" design $P --json > design.json
"$rkse" design $P --json --bandwidth-hz 120 --step-s 1e-4 --reset-direction balanced > design_bal.json
# The paper form is the rows sse_paper and rkse_paper of the registry (no --discrete-form in replay).
for e in sse rkse; do "$rkse" replay $R --estimator ${e}_paper --input "$golden/log20k.csv" --output replay_$e.csv 2>/dev/null; done
# pll and diff have their own flags now; 30 Hz was their old default (the shared --bandwidth-hz).
"$rkse" replay $R --estimator kkf --input "$golden/log20k.csv" --output replay_kkf.csv 2>/dev/null
"$rkse" replay $R --estimator pll --pll-bandwidth-hz 30 --input "$golden/log20k.csv" --output replay_pll.csv 2>/dev/null
"$rkse" replay $R --estimator diff --diff-cutoff-hz 30 --input "$golden/log20k.csv" --output replay_diff.csv 2>/dev/null
"$rkse" replay $R --estimator rkse_paper --bandwidth-hz 80 --reset-interval-s 2e-4 --input "$golden/log20k.csv" --output replay_rkse_t.csv 2>/dev/null
"$rkse" replay $R --estimator sse_paper --guard --input "$golden/log20k.csv" --output replay_sse_guard.csv 2>/dev/null
status=0
# design.json is checked against golden/design_paper.json instead: three numbers of it moved in
# their last digits when the Lyapunov solve stopped symmetrising P in place (Eigen aliasing:
# p21 was averaged with the already-averaged p12): P[0][1] -5.000000000000058e-07 and P[1][0]
# -5.000000000000039e-07 are now both -5.000000000000001e-07 (exact: -1/(2 k_y) = -5e-07), and
# H[1] 9.470060039577138e-12 is 9.470060039577065e-12. Everything else is byte for byte.
grep -v ' design.json$' "$golden/paper_form.sha256" | grep -v ' replay_sse_guard.csv$' | sha256sum --quiet -c - || status=1
# replay_sse_guard.csv is no longer the old release's: its guard (fixed thresholds) fired on this
# clean log while the SSE started at v = 0 and changed the estimates; the derived guard
# (docs/estimators.md "Sensor faults") flags nothing here, so the guarded output is the plain one.
cmp replay_sse_guard.csv replay_sse.csv || status=1
cmp design.json "$golden/design_paper.json" || status=1
"$rkse" design $P --emit-c emit_a.h --float --step-s 2e-4 --bandwidth-hz 40 || status=1
# every value line (a literal or symbol and its field name) of the old header, in order, is a line of the new one
values() { grep -E '^ +([-0-9]|\{+[-0-9]|RKSE_)' "$1"; }
awk 'NR == FNR { want[++n] = $0; next } i < n && $0 == want[i + 1] { ++i } END { if (i < n) { print "emit_a.h: missing line: " want[i + 1]; exit 1 } }' \
  <(values "$golden/emit_a.h") <(values emit_a.h) || status=1
[ "$(values "$golden/emit_a.h" | wc -l)" -gt 30 ] || { echo "emit_a.h: too few value lines found"; status=1; }
exit $status
