#!/usr/bin/env python3
"""The registry's renames (issue 22) change names only: a regenerated study JSON equals the one of
a revision before the renames with the renames applied to the old one. Usage:
  scripts/check-renames.py comparison a3f8552 docs/reproduction/estimators.json OUT/estimators.json
  scripts/check-renames.py faults a3f8552 docs/reproduction/faults.json OUT/faults.json
(a3f8552: the last commit before the registry.) Prints the rows missing, extra and differing."""
import json
import re
import subprocess
import sys

# Old name -> new name, per study (the comparison's rows; the fault study's, whose rkse was the
# scenario's paper form); reset directions as rkse design names them.
maps = {
    'comparison': {"sse": "sse_paper", "sse_current": "sse", "rkse": "rkse_paper", "rkse_current": "rkse",
                   "rkse_current_boundary": "rkse_boundary", "rkse_balanced": "rkse_paper_balanced",
                   "rkse_balanced_current": "rkse_balanced"},
    'faults': {"sse": "sse_paper", "rkse": "rkse_paper", "rkse_guarded": "rkse_paper_guarded",
               "rkse_guarded_bias": "rkse_paper_guarded_bias", "rkse_current": "rkse", "rkse_current_guarded": "rkse_guarded"},
}
import json, subprocess, sys
kind, old_rev, path, new_path = sys.argv[1:5]
old = json.loads(subprocess.check_output(['git', 'show', f'{old_rev}:{path}'], ))
new = json.load(open(new_path))
m = maps[kind]
def ren(x, key=None):
    if isinstance(x, dict): return {k: ren(v, k) for k, v in x.items()}
    if isinstance(x, list): return [ren(v) for v in x]
    if isinstance(x, str) and key == 'estimator': return m.get(x, x)
    if isinstance(x, str) and key == 'reset_direction': return {'paper_lyapunov': 'paper', 'balanced_lyapunov': 'balanced', 'position_only': 'position'}.get(x, x)
    return x
old = ren(old)
def rows(j): return {(r.get('scenario', r.get('fault', r.get('log'))), r['estimator']): r for r in j['rows']}
o, n = rows(old), rows(new)
print('rows old', len(o), 'new', len(n), 'missing', sorted(set(o) - set(n))[:5], 'extra', sorted(set(n) - set(o))[:5])
diff = [k for k in o if k in n and o[k] != n[k]]
print('differing rows', len(diff))
for k in diff[:5]:
    a, b = o[k], n[k]
    print(k, {kk: (a.get(kk), b.get(kk)) for kk in set(a) | set(b) if a.get(kk) != b.get(kk)})
others = {k: (old[k], new.get(k)) for k in old if k != 'rows' and old[k] != new.get(k)}
print('other keys differing', list(others)[:10])
