import csv, sys, statistics as st, collections, math
rows=[]
for f in sys.argv[1:]:
    rows+=list(csv.DictReader(open(f)))
cells=collections.OrderedDict()
for r in rows:
    cells.setdefault((r['class'],int(r['n'])),collections.defaultdict(dict))[r['solver']][int(r['seed'])]=r
def proven(r): return r['status'] in ('optimal','infeasible')
print("| class | N | runs | fb proven <= 1 s | fb proven (limit) | fb median / max s | fb median nodes (max) | certified | fb open: median gap | CBC proven | CBC median s | median CBC/fb | HiGHS proven | HiGHS median s | median HiGHS/fb | max |diff| both proven |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (c,n),by in cells.items():
    fb=by['formbench']; seeds=sorted(fb)
    t=[float(fb[s]['time_s']) for s in seeds]
    nodes=[int(fb[s]['nodes']) for s in seeds]
    p1=sum(1 for s in seeds if proven(fb[s]) and float(fb[s]['time_s'])<=1.0)
    pl=sum(1 for s in seeds if proven(fb[s]))
    cert=sum(1 for s in seeds if fb[s]['certified']=='1')
    gaps=[]
    for s_ in seeds:
        r=fb[s_]
        if not proven(r) and r.get('bound') and r['objective']:
            o,b=float(r['objective']),float(r['bound'])
            gaps.append((o-b)/max(abs(o),1e-9))
    gap=f"{100*st.median(gaps):.2g} % ({len(gaps)})" if gaps else "–"
    out=[c,str(n),str(len(seeds)),f"{p1}/{len(seeds)}",f"{pl}/{len(seeds)}",f"{st.median(t):.3g} / {max(t):.3g}",f"{st.median(nodes):.0f} ({max(nodes)})",str(cert),gap]
    diffs=[]
    for sol in ('cbc','highs'):
        if sol not in by: out+=['–','–','–']; continue
        o=by[sol]
        ts=[float(o[s]['time_s']) for s in seeds if s in o]
        pr=sum(1 for s in seeds if s in o and proven(o[s]))
        ratios=[float(o[s]['time_s'])/float(fb[s]['time_s']) for s in seeds if s in o]
        for s in seeds:
            if s in o and proven(o[s]) and proven(fb[s]) and o[s]['objective'] and fb[s]['objective']:
                diffs.append(abs(float(o[s]['objective'])-float(fb[s]['objective'])))
        out+=[f"{pr}/{len(seeds)}",f"{st.median(ts):.3g}",f"{st.median(ratios):.3g}x"]
    out.append(f"{max(diffs):.2g} ({len(diffs)})" if diffs else "– (0)")
    print("| "+" | ".join(out)+" |")
