# cpu_s.csv: per run id, CPU of the first (main) workspaces' worker, of the repeat (workspace name
# ending in _rep), and their mean (the value analyse.py uses).  python3 make_cpu.py cpu_runs.jsonl > cpu_s.csv
import json, csv, sys
main, rep = {}, {}
for f in sys.argv[1:]:
    for l in open(f):
        r = json.loads(l)
        if not r['id']: continue
        d = rep if r['ws'].endswith('_rep') else main
        d[r['id']] = r['cpu_s_reaped'] if r['cpu_s_reaped'] is not None else r['cpu_s_polled']
ids = sorted(set(main) | set(rep))
w = csv.writer(sys.stdout)
w.writerow(['id', 'cpu_s', 'cpu_s_first', 'cpu_s_repeat'])
for i in ids:
    a, b = main.get(i), rep.get(i)
    v = [x for x in (a, b) if x is not None]
    w.writerow([i, f'{sum(v)/len(v):.3f}', '' if a is None else a, '' if b is None else b])
