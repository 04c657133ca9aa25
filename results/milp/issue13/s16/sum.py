import csv, sys, statistics, collections
rows=collections.defaultdict(dict)
for name in sys.argv[1:]:
    for r in csv.DictReader(open(name)):
        rows[r['instance']][r['run']]=r
runs=sorted({k for d in rows.values() for k in d})
cls=collections.defaultdict(list)
for inst,d in rows.items(): cls[inst.rsplit('_seed',1)[0]].append((inst,d))
def proven(r): return r['status'] in ('optimal','infeasible')
for c,items in sorted(cls.items()):
    print(c, len(items))
    for t in runs:
        its=[d[t] for _,d in items if t in d]
        le1=sum(proven(r) and float(r['time_s'])<=1 for r in its); pr=sum(proven(r) for r in its)
        times=sorted(float(r['time_s']) for r in its)
        tot=sum(times)
        print(f"  {t}: {le1} <=1s, {pr} proven, median {statistics.median(times):.3f}, sum {tot:.1f}")
    for t in runs[1:]:
        rat=[float(d[t]['time_s'])/float(d['A']['time_s']) for _,d in items if t in d and proven(d[t]) and proven(d['A']) and max(float(d[t]['time_s']),float(d['A']['time_s']))>0.05]
        if rat: print(f"  median time {t}/A: {statistics.median(rat):.3f} over {len(rat)}")
    # disagreement
    for inst,d in items:
        ob=[float(r['objective']) for r in d.values() if r['status']=='optimal']
        if ob and max(ob)-min(ob)>1e-7*(1+abs(min(ob))): print('  DISAGREE',inst,ob)
