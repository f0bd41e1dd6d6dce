#!/usr/bin/env python3
"""Predicted scale-out of the Jagodnik 2010 study over MPI ranks (issue 27).

The inputs are the measurements of build/bench/bench_mpi (bench/RESULTS.md,
"Scale-out"); nothing else is assumed. A round evaluates b points, i.e.
J = 12 b movements, spread in blocks over W = ranks x threads workers:

  T_round = ceil(J / W) t_mean + (t_max - t_mean)     slowest block
          + c0 + c1 (ranks - 1)                        map(): latency + per-rank cost at rank 0
          + b s                                        rank 0's serial work per point

SA by speculation evaluates b = k = max(1, W // 12) trial points per round
(the study's default sa.speculation) and uses E(k) of them, p = acceptance
ratio:
  linear (the next k trials as if all were rejected): E(k) = (1 - (1-p)^k) / p,
    geometric until the first acceptance, <= 1/p;
  tree (the default; the k most probable nodes of the accept/reject tree,
    path probability p^accepted (1-p)^rejected, best-first as in
    optimisation/simulated_annealing.cpp): E(k) = the sum of the k chosen
    nodes' probabilities (each node is on the realised path with its path
    probability), computed here by the same selection; ~log2(k + 1) at p = 0.5.
    The cuts at the ends of temperatures (an accepted branch never crosses
    one) are left out: one per NT NS n = 2400 trials for 24 parameters.
CMA-ES evaluates its population (lambda = 13 for 24 parameters) per generation.

  python3 bench/scaleout_model.py [--t-mean-ms 4.2 --t-max-ms 5.2 --c0-us 110 --c1-us 6.4 --s-us 10 --p 0.48]
                                  [--speculation tree|linear]
"""
import argparse
import heapq
import math

ap = argparse.ArgumentParser()
ap.add_argument("--t-mean-ms", type=float, default=4.2)
ap.add_argument("--t-max-ms", type=float, default=5.2)
ap.add_argument("--c0-us", type=float, default=110.0)
ap.add_argument("--c1-us", type=float, default=6.4)
ap.add_argument("--s-us", type=float, default=10.0)
ap.add_argument("--p", type=float, default=0.48)
ap.add_argument("--threads", type=int, default=8, help="threads per rank of the hybrid layout")
ap.add_argument("--speculation", choices=["tree", "linear"], default="tree", help="SA's sa.speculation_mode")
ap.add_argument("--s-tree-us", type=float, default=None,
                help="rank 0's SA work per evaluated point with the tree (default: --s-us)")
a = ap.parse_args()
tm, tx, c0, c1, s = a.t_mean_ms / 1e3, a.t_max_ms / 1e3, a.c0_us / 1e6, a.c1_us / 1e6, a.s_us / 1e6
if a.speculation == "tree" and a.s_tree_us is not None:
    s = a.s_tree_us / 1e6


def round_s(points, workers, threads):
    ranks = max(1, workers // threads)
    comm = 0.0 if ranks == 1 else c0 + c1 * (ranks - 1)
    jobs = 12 * points
    return math.ceil(jobs / workers) * tm + (tx - tm if workers > 1 else 0.0) + comm + points * s


def used_linear(k, p):
    return (1.0 - (1.0 - p) ** k) / p


def used_tree_prefix(kmax, p):
    """E(k) for k = 0..kmax: expected trials taken from a round of the k
    most probable tree nodes (the sum of their path probabilities)."""
    frontier = [(-1.0, 0)]  # (-path probability, order offered): the C++ tie rule
    offered, total, out = 1, 0.0, [0.0]
    for _ in range(kmax):
        q, _ = heapq.heappop(frontier)
        total -= q
        out.append(total)
        heapq.heappush(frontier, (q * (1.0 - p), offered))      # rejected
        heapq.heappush(frontier, (q * p, offered + 1))          # accepted
        offered += 2
    return out


_tree = []


def used(k):
    global _tree
    if a.speculation == "linear":
        return used_linear(k, a.p)
    if k >= len(_tree):
        _tree = used_tree_prefix(max(k, 2 * len(_tree), 64), a.p)
    return _tree[k]


def sa_rate(workers, threads):
    k = max(1, workers // 12)
    return used(k) / round_s(k, workers, threads), k


def cmaes_rate(workers, threads, lam=13):
    return lam / round_s(lam, workers, threads)


base_sa = sa_rate(1, 1)[0]
base_cma = cmaes_rate(1, 1)
print(f"inputs: t_mean {a.t_mean_ms} ms, t_max {a.t_max_ms} ms, c0 {a.c0_us} us, c1 {a.c1_us} us/rank, "
      f"s {1e6 * s} us, p {a.p}, {a.threads} threads per rank, {a.speculation} speculation\n")
print("| cores | SA k | SA used evaluations/s | SA speed-up | CMA-ES (lambda 13) evaluations/s | CMA-ES speed-up | serial + communication share of an SA round |")
print("|---|---|---|---|---|---|---|")
for w in [1, 2, 8, 12, 16, 32, 64, 128, 256, 512, 1024]:
    t = min(a.threads, w)
    r, k = sa_rate(w, t)
    ranks = max(1, w // t)
    overhead = (0.0 if ranks == 1 else c0 + c1 * (ranks - 1)) + k * s
    print(f"| {w} | {k} | {r:.0f} | {r / base_sa:.1f} | {cmaes_rate(w, t):.0f} | {cmaes_rate(w, t) / base_cma:.1f} | "
          f"{100 * overhead / round_s(k, w, t):.1f} % |")

# The faithful protocol: 6 SA runs (2 seeds x 2, 16, 24 parameters) of
# 1 + 147 NT NS n evaluations, run side by side; cores split to even out.
evals = {2: 29401, 16: 235201, 24: 352801}
print("\nFaithful protocol (6 SA runs side by side; Table 4 and the CMA-ES extras add well under a minute):")
for cores in [64, 256, 1024]:
    best = None
    for w24 in range(12, cores // 2 + 1, 12):
        for w16 in range(12, (cores - 2 * w24) // 2 + 1, 12):
            w2 = (cores - 2 * w24 - 2 * w16) // 2
            if w2 < 1:
                continue
            times = []
            for n, w in ((24, w24), (16, w16), (2, w2)):
                rate, _ = sa_rate(w, min(a.threads, w))
                times.append(evals[n] / rate)
            if best is None or max(times) < best[0]:
                best = (max(times), w24, w16, w2, times)
    t, w24, w16, w2, times = best
    print(f"- {cores} cores: {t / 60:.1f} min (cores per run 24/16/2: {w24}/{w16}/{w2}; "
          f"runs {times[0] / 60:.1f} / {times[1] / 60:.1f} / {times[2] / 60:.1f} min)")
# One 24-parameter run on as many cores as help (up to 12 x 8192).
w_best = max(range(12, 12 * 8192 + 1, 12), key=lambda w: sa_rate(w, min(a.threads, w))[0])
rate_best, k_best = sa_rate(w_best, min(a.threads, w_best))
print(f"- unlimited cores: {evals[24] / rate_best / 60:.1f} min (the 24-parameter run: {evals[24]} evaluations; "
      f"its best is {w_best} cores, k = {k_best}, {used(k_best):.2f} used per round of "
      f"{1e3 * round_s(k_best, w_best, min(a.threads, w_best)):.2f} ms; beyond that "
      + ("the rank count's communication and rank 0's per-point work outgrow the log-slow gain in E(k))"
         if a.speculation == "tree" else f"E(k) stays below 1/p = {1 / a.p:.2f} while communication grows)"))
