# Paired statistics of the attention runs, torch vs fused backend, seeds 1-24 (docs/reproduction-fig3.2.md).
# Seeds 1-12: the "last 10 %" values of the tables in docs/reproduction-fig3.2.md; seeds 13-24: the summaries here.
#   /usr/bin/python3 paired_stats.py fused/summary.csv torch/summary.csv
import csv, sys, math, random
torch12=[945.9,849.4,966.3,884.9,954.0,939.3,912.4,959.1,937.7,815.0,927.4,913.7]
fused12=[869.7,842.5,791.4,889.9,774.3,885.3,773.6,935.9,917.7,803.9,816.4,980.2]
def read(p):
    d={}
    for r in csv.DictReader(open(p)):
        if r['kind']=='run': d[int(r['seed'])]=float(r['last10pct_team_reward'])
    return d
f=read(sys.argv[1]); t=read(sys.argv[2])
seeds=sorted(set(f)&set(t))
print('seeds 13+ both:', seeds)
for s in seeds: print(s, t[s], f[s], round(t[s]-f[s],1))
T=torch12+[t[s] for s in seeds]; F=fused12+[f[s] for s in seeds]
def stats(T,F,name):
    n=len(T); d=[a-b for a,b in zip(T,F)]
    md=sum(d)/n; sd=math.sqrt(sum((x-md)**2 for x in d)/(n-1))
    mt=sum(T)/n; mf=sum(F)/n
    st=math.sqrt(sum((x-mt)**2 for x in T)/(n-1)); sf=math.sqrt(sum((x-mf)**2 for x in F)/(n-1))
    welch=(mt-mf)/math.sqrt(st**2/n+sf**2/n)
    ahead=sum(1 for x in d if x>0)
    # permutation test on the paired signs (exact-ish, 200k samples)
    random.seed(0); cnt=0; N=200000
    for _ in range(N):
        s=sum(x if random.random()<0.5 else -x for x in d)/n
        if abs(s)>=abs(md): cnt+=1
    med=lambda v: sorted(v)[n//2] if n%2 else (sorted(v)[n//2-1]+sorted(v)[n//2])/2
    print(f"{name}: n={n} torch mean {mt:.1f} (sd {st:.1f}, median {med(T):.1f}), fused mean {mf:.1f} (sd {sf:.1f}, median {med(F):.1f}); torch-fused {md:+.1f} (s.e. {sd/math.sqrt(n):.1f}), paired t {md/(sd/math.sqrt(n)):.2f}, sign-flip p {cnt/N:.3f}, Welch t {welch:.2f}, torch ahead {ahead}/{n}")
stats(T,F,'seeds 1-'+str(12+len(seeds)))
stats([t[s] for s in seeds],[f[s] for s in seeds],'fresh seeds only')
def wilcoxon(d):
    d=[x for x in d if x!=0]; n=len(d)
    r=sorted(range(n), key=lambda i: abs(d[i])); ranks=[0]*n
    for k,i in enumerate(r): ranks[i]=k+1
    wp=sum(ranks[i] for i in range(n) if d[i]>0)
    mu=n*(n+1)/4; sig=math.sqrt(n*(n+1)*(2*n+1)/24)
    z=(wp-mu)/sig
    p=math.erfc(abs(z)/math.sqrt(2))
    return wp, z, p
d=[a-b for a,b in zip(T,F)]
print('24 seeds: median difference', sorted(d)[11:13], 'wilcoxon W+ z p', wilcoxon(d))
df=[t[s]-f[s] for s in seeds]
print('fresh: median diff', sorted(df)[5:7], 'wilcoxon', wilcoxon(df))
# excluding runs that collapsed (<500) in either backend
keep=[i for i in range(len(T)) if T[i]>500 and F[i]>500]
print('without collapsed pairs:', len(keep), 'torch', round(sum(T[i] for i in keep)/len(keep),1), 'fused', round(sum(F[i] for i in keep)/len(keep),1), 'wilcoxon', wilcoxon([T[i]-F[i] for i in keep]))
