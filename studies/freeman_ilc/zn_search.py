#!/usr/bin/python3
"""Which reading of Freeman et al. sec. 5.1 gives the paper's closed-loop
bandwidths 0.53/0.45/0.42/0.23/0.16 Hz for (b3+K_M2)/K_B2 = 0.03/0.07/0.4/0.8/1.5?

Searches, off-line and independently of the C++ design code:
  G(s)   eq. (21) as printed (omega_n = 0.85 pi); + ZOH or a pure delay
         (Ts = 0.01 s, 25 ms = one 40 Hz stimulation period, 50 ms); without
         the activation dynamics but with a delay (else Z-N has no Ku);
         K_B2 = 8 or 1 (the normalisation; per-model Z-N makes it irrelevant).
  tuning Ziegler-Nichols ultimate-gain rules (P 0.5Ku; PD 0.8Ku, Tu/8; the
         PID row without I 0.6Ku, Tu/8; "some overshoot" 0.33Ku, Tu/3; "no
         overshoot" 0.2Ku, Tu/3; Pessen 0.7Ku, 0.15Tu) and reaction-curve
         rules for an integrating plant (a = L/K_B2 from the ramp asymptote);
         PD on the error, with a derivative filter (N = 10), or with the
         derivative on the measurement.
  bandwidth  first |P| < 1/sqrt2 (-3 dB); |P| = 1 after the resonant peak;
         -3 dB below the peak; |P| = 1/2; phase -90, -180 deg; the open-loop
         gain crossover |CG| = 1.
then the best the continuous families can do (min over (Kp/Ku, Td/Tu) of the
worst relative error; also with omega_n free), and the scale-free shape of
the paper's numbers against what any Z-N PD gives.

Usage: /usr/bin/python3 zn_search.py [OUT.txt]   (~1 min; numpy + scipy)
"""
import sys

import numpy as np
from scipy.optimize import brentq, minimize

PAPER = np.array([0.53, 0.45, 0.42, 0.23, 0.16])
RATIOS = np.array([0.03, 0.07, 0.4, 0.8, 1.5])
WN = 0.85 * np.pi
W = np.logspace(-3, 2.3, 6000)  # rad/s


def plant(r, wn=WN, act=True, delay=0.0, zoh=0.0, kb2=8.0):
    def G(w):
        s = 1j * np.asarray(w, dtype=float)
        g = 1.0 / (s * (r * kb2 * s + kb2))
        if act:
            g = g * wn ** 2 / (s * s + 2 * wn * s + wn ** 2)
        if delay:
            g = g * np.exp(-delay * s)
        if zoh:
            g = g * (1 - np.exp(-zoh * s)) / (zoh * s)
        return g
    return G


def ultimate(G):
    ph = np.unwrap(np.angle(G(W)))
    i = int(np.argmax(ph < -np.pi))
    if ph[i] >= -np.pi:
        return None
    f = lambda w: np.unwrap(np.angle(G(np.array([W[i - 1], w]))))[-1] + np.pi
    wu = brentq(f, W[i - 1], W[i])
    return 1.0 / abs(G(wu)), 2 * np.pi / wu


def closed_loop(G, Kp, Kd, form="error", N=None):
    def C(w):
        s = 1j * np.asarray(w, dtype=float)
        return Kp + (Kd * s / (1 + Kd / (Kp * N) * s) if N else Kd * s)
    if form == "measurement":  # w = Kp e - Kd s y
        return lambda w: Kp * G(w) / (1 + C(w) * G(w))
    return lambda w: C(w) * G(w) / (1 + C(w) * G(w))


def crossing(fun, level, w0, w1):
    return brentq(lambda w: abs(fun(w)) - level, w0, w1)


def bandwidths(P, L):
    m = abs(P(W))
    out = {}
    i = int(np.argmax(m < 1 / np.sqrt(2)))
    out["-3dB"] = crossing(P, 1 / np.sqrt(2), W[i - 1], W[i])
    pk = int(np.argmax(m))
    if m[pk] > 1.0 + 1e-9:
        j = pk + int(np.argmax(m[pk:] < 1))
        out["0dB after peak"] = crossing(P, 1.0, W[j - 1], W[j])
    else:
        out["0dB after peak"] = np.nan
    j = pk + int(np.argmax(m[pk:] < m[pk] / np.sqrt(2)))
    out["-3dB below peak"] = crossing(P, m[pk] / np.sqrt(2), W[j - 1], W[j])
    j = int(np.argmax(m < 0.5))
    out["-6dB"] = crossing(P, 0.5, W[j - 1], W[j])
    ph = np.unwrap(np.angle(P(W)))
    for name, lev in (("phase -90", -np.pi / 2), ("phase -180", -np.pi)):
        j = int(np.argmax(ph < lev))
        out[name] = np.interp(lev, [ph[j], ph[j - 1]], [W[j], W[j - 1]]) if ph[j] < lev else np.nan
    lm = abs(L(W))
    j = int(np.argmax(lm < 1))
    out["gain crossover"] = crossing(L, 1.0, W[j - 1], W[j])
    out["peak"] = m[pk]
    return {k: (v / (2 * np.pi) if k != "peak" else v) for k, v in out.items()}


ULT = {"P 0.5Ku": (0.5, 0.0), "PD 0.8Ku Tu/8": (0.8, 1 / 8), "PID-row 0.6Ku Tu/8": (0.6, 1 / 8),
       "some-OS 0.33Ku Tu/3": (0.33, 1 / 3), "no-OS 0.2Ku Tu/3": (0.2, 1 / 3),
       "Pessen 0.7Ku 0.15Tu": (0.7, 0.15)}
RC = {"RC P 1/a": (1.0, 0.0), "RC PID-row 1.2/a L/2": (1.2, 0.5)}
GS = {"eq21": {}, "eq21+ZOH10ms": {"zoh": 0.01}, "eq21+delay25ms": {"delay": 0.025},
      "eq21+delay50ms": {"delay": 0.05}, "eq21 K_B2=1": {"kb2": 1.0},
      "no-act+delay25ms": {"act": False, "delay": 0.025},
      "no-act+delay100ms": {"act": False, "delay": 0.1}}
FORMS = [("error", None), ("error", 10), ("measurement", None)]


def stable(r, gkw, Kp, Kd, N=None, wn=WN):
    """Closed-loop poles in the open left half plane (delay/ZOH by a 2nd-order Pade)."""
    kb2 = gkw.get("kb2", 8.0)
    num, den = np.poly1d([1.0]), np.poly1d([r * kb2, kb2, 0.0])
    if gkw.get("act", True):
        num, den = num * wn ** 2, den * np.poly1d([1.0, 2 * wn, wn ** 2])
    T = gkw.get("delay", 0.0) + gkw.get("zoh", 0.0) / 2
    if T:
        num, den = num * np.poly1d([T * T / 12, -T / 2, 1.0]), den * np.poly1d([T * T / 12, T / 2, 1.0])
    if N:
        tau = Kd / (Kp * N)
        cn, cd = np.poly1d([Kp * tau + Kd, Kp]), np.poly1d([tau, 1.0])
    else:
        cn, cd = np.poly1d([Kd, Kp]), np.poly1d([1.0])
    return bool(np.all(np.real((den * cd + num * cn).roots) < 0))


def gains(rule, G, gkw, r):
    if rule in ULT:
        u = ultimate(G)
        if u is None:
            return None
        kf, tf = ULT[rule]
        return kf * u[0], kf * u[0] * tf * u[1]
    kf, tf = RC[rule]
    kb2 = gkw.get("kb2", 8.0)
    L = (2 / WN if gkw.get("act", True) else 0.0) + r + gkw.get("delay", 0.0) + gkw.get("zoh", 0.0) / 2
    a = L / kb2
    return kf / a, kf / a * tf * L


def main(out):
    lines = []
    p = lambda s="": lines.append(s)
    p("Freeman et al. sec. 5.1: search for the paper's bandwidths (zn_search.py)")
    p("paper (Hz): " + " ".join(f"{v:.2f}" for v in PAPER) + "  for ratios " + " ".join(f"{r:g}" for r in RATIOS))
    p()
    rows = []
    for gname, gkw in GS.items():
        for rule in list(ULT) + list(RC):
            for form, N in FORMS:
                if rule in ("P 0.5Ku", "RC P 1/a") and (N or form == "measurement"):
                    continue
                res = []
                for r in RATIOS:
                    G = plant(r, **gkw)
                    k = gains(rule, G, gkw, r)
                    if k is None or not stable(r, gkw, k[0], k[1], N):
                        res = None
                        break
                    C = lambda w, Kp=k[0], Kd=k[1]: (Kp + (Kd * 1j * w / (1 + Kd / (Kp * N) * 1j * w) if N else Kd * 1j * w))
                    P = closed_loop(G, k[0], k[1], form, N)
                    res.append(bandwidths(P, lambda w, C=C, G=G: C(w) * G(w)))
                if res is None:
                    continue
                for d in res[0]:
                    if d == "peak":
                        continue
                    v = np.array([x[d] for x in res])
                    err = np.max(np.abs(v / PAPER - 1)) if np.all(np.isfinite(v)) else np.inf
                    form_s = form + (f" N={N}" if N else "")
                    rows.append((err, gname, rule, form_s, d, v, max(x["peak"] for x in res)))
    rows.sort(key=lambda x: x[0])
    p(f"1) {len(rows)} discrete interpretations (G x rule x PD form x bandwidth definition); best 25 by worst relative error:")
    fmt = lambda x: f"{x[0]*100:6.1f} %  {x[1]:18s} {x[2]:21s} {x[3]:12s} {x[4]:16s} " + " ".join(f"{v:.3f}" for v in x[5]) + f"  peak|P|<={x[6]:.2f}"
    for x in rows[:25]:
        p(fmt(x))
    p("current default (eq21, PD 0.8Ku Tu/8, error, -3dB):")
    for x in rows:
        if x[1] == "eq21" and x[2] == "PD 0.8Ku Tu/8" and x[3] == "error" and x[4] == "-3dB":
            p(fmt(x))
    n10 = sum(1 for x in rows if x[0] <= 0.10)
    p(f"interpretations within +-10 % on all five: {n10}")
    p()

    # 2) continuous families
    def bw_cont(r, kf, tf, defn, wn=WN, form="error"):
        G = plant(r, wn=wn)
        Ku, Tu = ultimate(G)
        Kp, Kd = kf * Ku, kf * Ku * tf * Tu
        if not stable(r, {}, Kp, Kd, wn=wn):
            raise ValueError("unstable closed loop")
        P = closed_loop(G, Kp, Kd, form)
        m = abs(P(W))
        if defn == "-3dB":
            i = int(np.argmax(m < 1 / np.sqrt(2)))
            return crossing(P, 1 / np.sqrt(2), W[i - 1], W[i]) / (2 * np.pi)
        pk = int(np.argmax(m))
        if m[pk] <= 1.0 + 1e-9:
            return np.nan
        j = pk + int(np.argmax(m[pk:] < 1))
        return crossing(P, 1.0, W[j - 1], W[j]) / (2 * np.pi)

    def minimax(defn, free_wn=False, form="error", keep=range(5)):
        keep = list(keep)
        def f(x):
            kf, tf = np.exp(x[:2])
            wn = np.exp(x[2]) if free_wn else WN
            try:
                v = np.array([bw_cont(RATIOS[i], kf, tf, defn, wn, form) for i in keep])
            except Exception:
                return 10.0
            return 10.0 if not np.all(np.isfinite(v)) else np.max(np.abs(np.log(v / PAPER[keep])))
        best = None
        starts = [(a, b, WN) for a, b in [(0.5, 0.05), (0.8, 0.125), (0.33, 0.33), (0.2, 0.33), (1.0, 0.5)]]
        if free_wn:
            starts += [(a, b, 3.6) for a, b in [(0.5, 0.25), (0.23, 0.5), (0.8, 0.125)]]
        for kf0, tf0, wn0 in starts:
            x0 = [np.log(kf0), np.log(tf0)] + ([np.log(wn0)] if free_wn else [])
            res = minimize(f, x0, method="Nelder-Mead", options={"maxiter": 600, "xatol": 1e-4, "fatol": 1e-6})
            if best is None or res.fun < best.fun:
                best = res
        kf, tf = np.exp(best.x[:2])
        wn = np.exp(best.x[2]) if free_wn else WN
        v = np.array([bw_cont(RATIOS[i], kf, tf, defn, wn, form) for i in keep])
        return np.max(np.abs(v / PAPER[keep] - 1)), kf, tf, wn, v

    p("2) best continuous Z-N-type PD (Kp = a Ku, Td = b Tu, a and b free), worst relative error over the five:")
    for defn in ["-3dB", "0dB"]:
        for form in ["error", "measurement"]:
            if form == "measurement" and defn == "0dB":
                continue
            e, kf, tf, wn, v = minimax(defn, form=form)
            p(f"   {defn:5s} D on {form:11s}: {e*100:5.1f} %  a={kf:.3f} b={tf:.3f}  " + " ".join(f"{x:.3f}" for x in v))
    for defn in ["-3dB", "0dB"]:
        e, kf, tf, wn, v = minimax(defn, free_wn=True)
        p(f"   {defn:5s} omega_n free too : {e*100:5.1f} %  a={kf:.3f} b={tf:.3f} omega_n={wn:.3f} rad/s "
          f"(paper {WN:.3f})  " + " ".join(f"{x:.3f}" for x in v))
    for drop in range(5):
        e, kf, tf, wn, v = minimax("-3dB", keep=[i for i in range(5) if i != drop])
        p(f"   -3dB without ratio {RATIOS[drop]:g}: {e*100:5.1f} %  a={kf:.3f} b={tf:.3f}")
    p()

    # 3) scale-free shape
    p("3) shape: bandwidth ratios between neighbouring models (independent of any common scale)")
    pr = PAPER[:-1] / PAPER[1:]
    p("   paper                  " + " ".join(f"{x:.3f}" for x in pr))
    grid = []
    for kf in [0.1, 0.2, 0.33, 0.5, 0.6, 0.7, 0.8, 0.95]:
        for tf in [0.0, 0.05, 0.125, 0.2, 0.33, 0.5]:
            try:
                v = np.array([bw_cont(r, kf, tf, "-3dB") for r in RATIOS])
            except Exception:
                continue
            grid.append(v[:-1] / v[1:])
    grid = np.array(grid)
    p("   Z-N PD grid (-3 dB) min " + " ".join(f"{x:.3f}" for x in grid.min(axis=0)))
    p("                       max " + " ".join(f"{x:.3f}" for x in grid.max(axis=0)))
    p(f"   ({len(grid)} rules: Kp/Ku in 0.1..0.95, Td/Tu in 0..0.5; columns 0.03/0.07, 0.07/0.4, 0.4/0.8, 0.8/1.5)")
    text = "\n".join(lines) + "\n"
    if out:
        with open(out, "w") as f:
            f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
