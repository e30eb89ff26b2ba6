# Records per-run CPU of jamflow workers: polls each worker's utime+stime and the parent's
# cutime+cstime (exact once a worker is reaped). Standard library only.
# Usage: python3 cpumon.py JAMFLOW_BINARY OUT.jsonl &   (start before `jamflow run`, stop it by its pid)
import os, sys, time, json
tck = os.sysconf('SC_CLK_TCK')
BIN = sys.argv[1] if len(sys.argv) > 1 else '/tmp/h23/jamflow'
out = open(sys.argv[2] if len(sys.argv) > 2 else 'cpu_runs.jsonl', 'a')
def stat(pid):
    try:
        s = open(f'/proc/{pid}/stat').read()
    except OSError:
        return None
    f = s[s.rfind(')') + 2:].split()
    return [int(x) for x in f[11:15]]  # utime stime cutime cstime
def cmd(pid):
    try:
        return open(f'/proc/{pid}/cmdline').read().split('\0')
    except OSError:
        return None
workers = {}   # pid -> dict(id, ws, ppid, last_cpu)
parents = {}   # pid -> last cutime+cstime
while True:
    for d in os.listdir('/proc'):
        if not d.isdigit() or int(d) in workers: continue
        c = cmd(d)
        if c and len(c) > 2 and c[0] == BIN and c[1] == 'worker':
            pid = int(d)
            ppid = int(open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()[1])
            ws = c[c.index('--workspace') + 1]
            workers[pid] = dict(id=[x for x in c if x][-1], ws=ws, ppid=ppid, last=0, t0=time.time())
            ps = stat(ppid)
            if ps and ppid not in parents: parents[ppid] = ps[2] + ps[3]
    for pid, w in list(workers.items()):
        s = stat(pid)
        if s is not None and s[0] + s[1] >= w['last']:
            w['last'] = s[0] + s[1]
            continue
        if s is not None: continue
        # gone: wait for the parent to reap it
        time.sleep(0.3)
        ps = stat(w['ppid'])
        exact = None
        if ps is not None:
            now = ps[2] + ps[3]
            exact = (now - parents.get(w['ppid'], now)) / tck
            parents[w['ppid']] = now
        out.write(json.dumps(dict(id=w['id'], ws=w['ws'], cpu_s_polled=w['last'] / tck, cpu_s_reaped=exact,
                                  t_start=w['t0'], t_end=time.time())) + '\n')
        out.flush()
        del workers[pid]
    time.sleep(0.25)
