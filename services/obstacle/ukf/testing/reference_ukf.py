#!/usr/bin/env python3
"""Cross-checks xhmap-ukf-filter against an independent UKF in plain Python.

The reference follows the textbook equations (and filterpy's order of
operations: sigma points drawn again from the prior before the update) with
no third-party modules. Both stereo models and all three sigma-point schemes
are run on seeded measurements; every output number must agree to 1e-9
(relative, or absolute for values near 0).

Usage: reference_ukf.py PATH_TO_xhmap-ukf-filter
"""

import math
import random
import subprocess
import sys

TOLERANCE = 1e-9


def cholesky(a):
    n = len(a)
    l = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = a[i][j] - sum(l[i][k] * l[j][k] for k in range(j))
            if i == j:
                if s <= 0.0:
                    raise ValueError("not positive definite")
                l[i][i] = math.sqrt(s)
            else:
                l[i][j] = s / l[j][j]
    return l


def weights(scheme, n, alpha, beta, kappa):
    """Returns (scale, wm, wc, first): points x +- columns of chol(scale P)."""
    if scheme == "simon":
        w = [0.0] + [1.0 / (2 * n)] * (2 * n)
        return n, w, list(w), 1
    if scheme == "julier":
        w = [kappa / (n + kappa)] + [1.0 / (2 * (n + kappa))] * (2 * n)
        return n + kappa, w, list(w), 0
    lam = alpha * alpha * (n + kappa) - n
    wm = [lam / (n + lam)] + [1.0 / (2 * (n + lam))] * (2 * n)
    wc = list(wm)
    wc[0] = wm[0] + 1.0 - alpha * alpha + beta
    return n + lam, wm, wc, 0


def sigma_points(x, p, scale):
    n = len(x)
    l = cholesky([[scale * v for v in row] for row in p])
    pts = [list(x)]
    pts += [[x[r] + l[r][i] for r in range(n)] for i in range(n)]
    pts += [[x[r] - l[r][i] for r in range(n)] for i in range(n)]
    return pts


def mean(points, w, first):
    dim = len(points[0])
    return [sum(w[i] * points[i][r] for i in range(first, len(points))) for r in range(dim)]


def covariance(a, am, b, bm, w, first, add=None):
    rows, cols = len(am), len(bm)
    c = [[0.0] * cols for _ in range(rows)]
    for i in range(first, len(a)):
        for r in range(rows):
            for s in range(cols):
                c[r][s] += w[i] * (a[i][r] - am[r]) * (b[i][s] - bm[s])
    if add is not None:
        for r in range(rows):
            for s in range(cols):
                c[r][s] += add[r][s]
    return c


def diag(values):
    return [[values[r] if r == s else 0.0 for s in range(len(values))] for r in range(len(values))]


class Reference:
    def __init__(self, model, f, b, cx, scheme, alpha, beta, kappa, q, r, p0):
        self.model = model
        self.f, self.b, self.cx = f, b, cx
        n = 2 if model == "const-position" else 4
        self.scale, self.wm, self.wc, self.first = weights(scheme, n, alpha, beta, kappa)
        self.q, self.r, self.p = diag(q), diag(r), diag(p0)
        self.x = None
        self.iz, self.ix = (0, 1) if model == "const-position" else (1, 0)

    def fx(self, x, dt):
        if self.model == "const-position":
            return list(x)
        return [x[0] + dt * x[2], x[1] + dt * x[3], x[2], x[3]]

    def hx(self, x):
        z = x[self.iz]
        return [self.f * self.b / z, self.f * x[self.ix] / z + self.cx]

    def start(self, d, u):
        z = self.f * self.b / d
        x = [0.0] * len(self.p)
        x[self.iz] = z
        x[self.ix] = (u - self.cx) * z / self.f
        self.x = x

    def step(self, dt, y):
        pts = [self.fx(s, dt) for s in sigma_points(self.x, self.p, self.scale)]
        x = mean(pts, self.wm, self.first)
        p = covariance(pts, x, pts, x, self.wc, self.first, self.q)
        pts = sigma_points(x, p, self.scale)
        ys = [self.hx(s) for s in pts]
        ym = mean(ys, self.wm, self.first)
        s = covariance(ys, ym, ys, ym, self.wc, self.first, self.r)
        pxy = covariance(pts, x, ys, ym, self.wc, self.first)
        det = s[0][0] * s[1][1] - s[0][1] * s[1][0]
        si = [[s[1][1] / det, -s[0][1] / det], [-s[1][0] / det, s[0][0] / det]]
        n = len(x)
        k = [[sum(pxy[i][m] * si[m][j] for m in range(2)) for j in range(2)] for i in range(n)]
        nu = [y[0] - ym[0], y[1] - ym[1]]
        self.x = [x[i] + k[i][0] * nu[0] + k[i][1] * nu[1] for i in range(n)]
        ks = [[sum(k[i][m] * s[m][j] for m in range(2)) for j in range(2)] for i in range(n)]
        self.p = [[p[i][j] - sum(ks[i][m] * k[j][m] for m in range(2)) for j in range(n)]
                  for i in range(n)]
        self.p = [[0.5 * (self.p[i][j] + self.p[j][i]) for j in range(n)] for i in range(n)]
        return [v for row in self.p for v in row]


def measurements(model, rng):
    f, b, cx = 486.0, 0.12, 319.5
    rows = []
    x, z, vx, vz = 0.4, 3.0, 0.2, -0.3
    t = 0.0
    for k in range(40):
        if model == "const-velocity":
            x, z = 0.4 + vx * t, 3.0 + vz * t
        d = f * b / z + rng.gauss(0.0, 0.4)
        u = f * x / z + cx + rng.gauss(0.0, 1.5)
        rows.append((t, d, u))
        t += 1.0 / 15.0 if k % 7 else 2.0 / 15.0
    return f, b, cx, rows


def fmt(v):
    return repr(float(v))


def run_case(binary, model, scheme, alpha, beta, kappa, seed):
    rng = random.Random(seed)
    f, b, cx, rows = measurements(model, rng)
    if model == "const-position":
        q, r, p0 = [1e-4, 1e-4], [0.16, 2.25], [0.05, 0.01]
    else:
        q, r, p0 = [1e-4, 1e-4, 1e-3, 1e-3], [0.16, 2.25], [0.01, 0.05, 0.5, 0.5]
    args = [binary, "--focal", fmt(f), "--baseline", fmt(b), "--cx", fmt(cx), "--model", model,
            "--scheme", scheme, "--alpha", fmt(alpha), "--beta", fmt(beta), "--kappa", fmt(kappa),
            "--q", ",".join(map(fmt, q)), "--r", ",".join(map(fmt, r)),
            "--p0", ",".join(map(fmt, p0))]
    text = "t,d,u\n" + "".join("%r,%r,%r\n" % row for row in rows)
    out = subprocess.run(args, input=text, capture_output=True, text=True, check=True).stdout
    lines = out.strip().split("\n")[1:]
    ref = Reference(model, f, b, cx, scheme, alpha, beta, kappa, q, r, p0)
    ref.start(rows[0][1], rows[0][2])
    worst = 0.0
    previous = rows[0][0]
    for line, (t, d, u) in zip(lines, rows):
        cov = ref.step(t - previous, (d, u))
        previous = t
        expected = [t] + ref.x + cov
        got = [float(v) for v in line.split(",")]
        if len(got) != len(expected):
            raise AssertionError("%s %s: %d columns, expected %d" %
                                 (model, scheme, len(got), len(expected)))
        for g, e in zip(got, expected):
            worst = max(worst, abs(g - e) / max(1.0, abs(e)))
    if len(lines) != len(rows):
        raise AssertionError("%s %s: %d rows, expected %d" % (model, scheme, len(lines), len(rows)))
    return worst


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    binary = sys.argv[1]
    cases = [("simon", 1.0, 2.0, 0.0), ("julier", 1.0, 2.0, 1.0), ("julier", 1.0, 2.0, -1.0),
             ("merwe", 0.5, 2.0, 0.0), ("merwe", 1.0, 2.0, 1.0)]
    failed = 0
    for model in ("const-position", "const-velocity"):
        for seed, (scheme, alpha, beta, kappa) in enumerate(cases):
            if model == "const-position" and scheme == "julier" and kappa < 0:
                kappa = 0.5  # n + kappa must stay positive for n = 2
            worst = run_case(binary, model, scheme, alpha, beta, kappa, seed)
            ok = worst <= TOLERANCE
            failed += 0 if ok else 1
            print("%-15s %-6s alpha=%g beta=%g kappa=%g: max relative difference %.2e %s" %
                  (model, scheme, alpha, beta, kappa, worst, "ok" if ok else "FAIL"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
