"""Summarise a compilelog.py log: compile CPU per engine, per top-level entry point (and the tests
that triggered it), per test file, exclusive per function. python analyze.py LOG [N]; METRIC=t for wall."""
import json, sys, collections, re, os
K = os.environ.get("METRIC", "c")
recs = [r for r in (json.loads(l) for l in open(sys.argv[1])) if "c" in r]
bypid = collections.defaultdict(list)
for r in recs: bypid[r["pid"]].append(r)
def short(m):
    m = m.replace("stickslip_engine_stickslip_models_", "E:").replace("stickslip_kernel_stickslip_models_", "K:")
    return re.sub(r"_[0-9a-f]{16}$", "", m)
top = []  # (pid, mod, fn, test, dur, t0)
excl = collections.Counter()
for pid, rs in bypid.items():
    stack = []
    for r in rs:
        if r["k"] == "s":
            stack.append([r, 0.0])
        elif r["k"] == "e":
            if not stack: continue
            s, child = stack.pop()
            d = r[K] - s[K]
            excl[(short(s["mod"]), s["fn"])] += d - child
            if stack: stack[-1][1] += d
            else: top.append((pid, short(s["mod"]), s["fn"], s["test"], d, s["t"]))
tot = sum(t[4] for t in top)
print(f"total top-level compile seconds (sum over workers): {tot:.0f}  n_top={len(top)}")
bymod = collections.defaultdict(float); bymodpid = collections.defaultdict(set)
for t in top:
    bymod[t[1]] += t[4]; bymodpid[t[1]].add(t[0])
print("\n== per module (engine/variant): seconds, workers that compiled something of it")
for m, d in sorted(bymod.items(), key=lambda x: -x[1]):
    print(f"{d:8.1f}  pids={len(bymodpid[m])}  {m}")
print("\n== top-level entry compiles per (module, fn): seconds, count, tests")
g = collections.defaultdict(list)
for t in top: g[(t[1], t[2])].append(t)
for k, v in sorted(g.items(), key=lambda x: -sum(t[4] for t in x[1]))[:int(sys.argv[2]) if len(sys.argv) > 2 else 80]:
    print(f"{sum(t[4] for t in v):8.1f} x{len(v)}  {k[0]}.{k[1]}  <- " + "; ".join(sorted({t[3].split('::')[0].replace('tests/','') + ('@'+str(t[0])) for t in v}))[:300])
print("\n== compile seconds by test file")
bt = collections.Counter()
for t in top: bt[t[3].split("::")[0]] += t[4]
for k, v in bt.most_common(40): print(f"{v:8.1f}  {k}")
print("\n== exclusive compile by function (top 30)")
for k, v in excl.most_common(30): print(f"{v:8.1f}  {k[0]}.{k[1]}")
