# Paired statistics of the attention runs, torch vs fused backend, seeds 1-24
# (docs/reproduction-fig3.2.md). Reads the "last 10 %" team reward of every attention run
# from the committed `perimeter curves` summaries:
#   torch: torch_backend_seeds1-6, paired_seeds7-12/torch, paired_seeds13-24/torch
#   fused: fused_backend (1-3), fused_backend_seeds4-6, paired_seeds7-12/fused, paired_seeds13-24/fused
# Arguments fused=PATH / torch=PATH add (or, seed for seed, replace) runs from other summaries:
#   /usr/bin/python3 paired_stats.py [fused=runs/fused/curves/summary.csv torch=runs/torch/curves/summary.csv]
import csv, math, os, random, sys

HERE = os.path.dirname(os.path.abspath(__file__))
GRID = os.path.dirname(HERE)
COMMITTED = {
    'torch': ['torch_backend_seeds1-6', 'paired_seeds7-12/torch', 'paired_seeds13-24/torch'],
    'fused': ['fused_backend', 'fused_backend_seeds4-6', 'paired_seeds7-12/fused',
              'paired_seeds13-24/fused'],
}
FRESH_FROM = 13  # seeds >= 13 were first run for this comparison


def read(path):
    d = {}
    for r in csv.DictReader(open(path)):
        if r['kind'] == 'run' and r['embedding'] == 'attention':
            d[int(r['seed'])] = float(r['last10pct_team_reward'])
    return d


runs = {b: {} for b in COMMITTED}
for b, dirs in COMMITTED.items():
    for d in dirs:
        runs[b].update(read(os.path.join(GRID, d, 'summary.csv')))
for arg in sys.argv[1:]:
    b, sep, path = arg.partition('=')
    if not sep or b not in runs:
        sys.exit(f"paired_stats.py: expected fused=PATH or torch=PATH, got '{arg}'")
    runs[b].update(read(path))
seeds = sorted(set(runs['torch']) & set(runs['fused']))
print('seeds with both backends:', seeds)
for s in seeds:
    t, f = runs['torch'][s], runs['fused'][s]
    print(s, t, f, round(t - f, 1))


def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2


def wilcoxon(d):
    # Signed-rank test, normal approximation, zero differences dropped.
    d = [x for x in d if x != 0]
    n = len(d)
    order = sorted(range(n), key=lambda i: abs(d[i]))
    ranks = [0] * n
    for k, i in enumerate(order):
        ranks[i] = k + 1
    wp = sum(ranks[i] for i in range(n) if d[i] > 0)
    mu = n * (n + 1) / 4
    sig = math.sqrt(n * (n + 1) * (2 * n + 1) / 24)
    z = (wp - mu) / sig
    return wp, z, math.erfc(abs(z) / math.sqrt(2))


def stats(ss, name):
    T = [runs['torch'][s] for s in ss]
    F = [runs['fused'][s] for s in ss]
    n = len(T)
    if n < 2:
        print(f"{name}: fewer than 2 paired seeds")
        return
    d = [a - b for a, b in zip(T, F)]
    md = sum(d) / n
    sd = math.sqrt(sum((x - md) ** 2 for x in d) / (n - 1))
    mt, mf = sum(T) / n, sum(F) / n
    st = math.sqrt(sum((x - mt) ** 2 for x in T) / (n - 1))
    sf = math.sqrt(sum((x - mf) ** 2 for x in F) / (n - 1))
    welch = (mt - mf) / math.sqrt(st ** 2 / n + sf ** 2 / n)
    ahead = sum(1 for x in d if x > 0)
    # Sign-flip permutation test of the mean paired difference (200 k samples).
    random.seed(0)
    N, cnt = 200000, 0
    for _ in range(N):
        if abs(sum(x if random.random() < 0.5 else -x for x in d) / n) >= abs(md):
            cnt += 1
    wp, z, p = wilcoxon(d)
    print(f"{name}: n={n} torch mean {mt:.1f} (sd {st:.1f}, median {median(T):.1f}), fused mean "
          f"{mf:.1f} (sd {sf:.1f}, median {median(F):.1f}); torch-fused {md:+.1f} (s.e. "
          f"{sd / math.sqrt(n):.1f}, median {median(d):+.1f}), paired t {md / (sd / math.sqrt(n)):.2f}, "
          f"sign-flip p {cnt / N:.3f}, Welch t {welch:.2f}, signed-rank W+ {wp} z {z:.2f} p {p:.3f}, "
          f"torch ahead {ahead}/{n}")


stats(seeds, f'seeds {seeds[0]}-{seeds[-1]}')
stats([s for s in seeds if s >= FRESH_FROM], f'fresh seeds (>= {FRESH_FROM}) only')
# Without pairs where either backend collapsed (last 10 % under +500).
stats([s for s in seeds if runs['torch'][s] > 500 and runs['fused'][s] > 500],
      'without collapsed pairs')
