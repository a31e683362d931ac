#!/usr/bin/python3
"""Independent symbolic reference for the nine-link planar biped's dynamics.

Builds the Lagrangian of the chain in /work/shared/reference/conventions.md directly in the
paper's relative coordinates q0..q8, derives M(q), C(q, qdot) and G(q) with SymPy and writes
numeric fixtures that the C++ implementation is tested against.  Nothing here reads the C++
code: the point is a second, independent derivation of the same model.

    /usr/bin/python3 tests/symbolic/derive_dynamics.py --out tests/fixtures/symbolic_dynamics.json
    /usr/bin/python3 tests/symbolic/derive_dynamics.py --check tests/fixtures/symbolic_dynamics.json

Equation of motion convention: M(q) qdd + C(q, qdot) + G(q) = tau, where C holds every
velocity-product term (C = Mdot qdot - dT/dq) and G = dV/dq.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import sympy as sp

SEED = 20240613
GRAVITY = 9.81
UPRIGHT = [1.92, 1.92, 1.57, 0.0, 0.0, 0.0, 0.0, 1.57, 1.92]
REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GENERATOR = "tests/symbolic/derive_dynamics.py"
DEFAULT_OUT = "tests/fixtures/symbolic_dynamics.json"

# Table 1, in chain positions.  Lengths, d and inertias are left/right symmetric, so the same
# arrays serve both stances; only the masses are permuted when the stance changes.
LENGTH = [0.1077, 0.05, 0.502, 0.431, 0.827, 0.431, 0.502, 0.05, 0.1077]
DIST = [0.0828, 0.05, 0.267, 0.247, 0.280, 0.247, 0.267, 0.05, 0.0828]
INERTIA = [1 / 6000, 1 / 6000, 0.105, 0.089, 2.350, 0.089, 0.105, 1 / 6000, 1 / 6000]
NOMINAL_MASS = [0.6, 0.6, 4.55, 7.63, 49.0, 7.63, 4.55, 0.6, 0.6]  # physical links 1..9


def actual_masses(t):
    """Table 1 'actual' column, by physical link (1 right toe .. 9 left toe)."""
    return [1.6 * math.cos(t), 2.4, 4.55 * math.sin(t), 9.63, 55.0, 9.63, 9.10, 1.2, 0.8]


def chain_masses(physical, stance):
    # Left stance reads the chain from the left toe: position k is physical link 10 - k
    # (torso stays 5).  An uncertainty belongs to a physical link, not to a chain slot.
    return list(physical) if stance == "right" else list(reversed(physical))


def absolute_angles(q, pi):
    """conventions.md angle map; `pi` is passed so SymPy gets an exact pi, numpy a float."""
    phi = [q[0]]
    phi.append(phi[0] + pi - q[1])
    phi.append(phi[1] - q[2])
    phi.append(phi[2] + q[3])
    phi.append(phi[3] + q[4])
    phi.append(phi[4] + q[5] - pi)
    phi.append(phi[5] + q[6])
    phi.append(phi[6] + q[7])
    phi.append(phi[7] + q[8] - pi)
    return phi


def kinematics(q, cos, sin, pi):
    """Joint points 0..8 plus swing toe tip, and centres of mass of chain links 1..9.

    Written once over (cos, sin, pi) so the SymPy derivation and the numpy cross-check
    share only this reading of conventions.md, not any derived quantity.
    """
    phi = absolute_angles(q, pi)
    e = [(cos(p), sin(p)) for p in phi]
    pts = [(0, 0)]
    for k in range(4):  # stance side: toe tip -> ball -> ankle -> knee -> hip
        pts.append((pts[-1][0] + LENGTH[k] * e[k][0], pts[-1][1] + LENGTH[k] * e[k][1]))
    hip = pts[4]
    pts.append(hip)  # joint 5: the swing hip sits on the same point as joint 4
    for k in range(5, 9):  # swing side starts at the hip, not at the head end of the torso
        pts.append((pts[-1][0] + LENGTH[k] * e[k][0], pts[-1][1] + LENGTH[k] * e[k][1]))
    # Proximal point of each chain link: links 1-4 from pts[0..3], torso and swing thigh
    # from the hip, then the swing joints.
    proximal = [pts[0], pts[1], pts[2], pts[3], hip, hip, pts[6], pts[7], pts[8]]
    com = []
    for k in range(9):
        # d is measured from the end nearer the stance toe tip, which is the proximal end on
        # the stance side and torso, the distal end on the swing side.
        r = DIST[k] if k < 5 else LENGTH[k] - DIST[k]
        com.append((proximal[k][0] + r * e[k][0], proximal[k][1] + r * e[k][1]))
    return pts, com, phi


def derive():
    """Lagrangian in q -> M, C, G; returns lambdified numeric functions."""
    q = sp.symbols("q0:9")
    qd = sp.symbols("qd0:9")
    m = sp.symbols("m1:10")  # chain-position masses, symbolic: one derivation for all cases
    g = sp.Symbol("g")
    pts, com, phi = kinematics(q, sp.cos, sp.sin, sp.pi)

    def ddt(expr):  # total time derivative along the trajectory q(t)
        return sum(sp.diff(expr, q[i]) * qd[i] for i in range(9))

    T = 0
    V = 0
    for k in range(9):
        vx, vy, w = ddt(com[k][0]), ddt(com[k][1]), ddt(phi[k])
        T += sp.Rational(1, 2) * m[k] * (vx ** 2 + vy ** 2) + sp.Rational(1, 2) * sp.nsimplify(INERTIA[k]) * w ** 2
        V += m[k] * g * com[k][1]

    # T is a quadratic form in qdot, so its Hessian in qdot is M(q) exactly.
    M = sp.hessian(T, qd)
    # Lagrange: d/dt(dT/dqd) - dT/dq + dV/dq = tau.  With dT/dqd = M qd, the qdd terms are
    # exactly M qdd, and what is left of d/dt(M qd) is Jacobian_q(M qd) qd = Mdot qd.
    p = M * sp.Matrix(qd)
    C = p.jacobian(q) * sp.Matrix(qd) - sp.Matrix([sp.diff(T, qi) for qi in q])
    G = sp.Matrix([sp.diff(V, qi) for qi in q])

    args_q, args_qd, args_m = list(q), list(qd), list(m)
    f = {
        "M": sp.lambdify([args_q, args_m], M, "numpy", cse=True),
        "C": sp.lambdify([args_q, args_qd, args_m], C, "numpy", cse=True),
        "G": sp.lambdify([args_q, args_m, g], G, "numpy", cse=True),
        "T": sp.lambdify([args_q, args_qd, args_m], T, "numpy", cse=True),
        "V": sp.lambdify([args_q, args_m, g], V, "numpy", cse=True),
        "points": sp.lambdify([args_q], sp.Matrix(pts), "numpy"),
        "com": sp.lambdify([args_q], sp.Matrix(com), "numpy"),
    }
    return f


def numeric_mass(q, m):
    """M from plain numpy kinematics, sum of m J'J + I w'w, with the Jacobians by complex step
    (exact to round-off), so the finite differences below carry only their own error."""
    q = np.asarray(q, dtype=float)
    h = 1e-30
    J = np.zeros((9, 2, 9))  # link, xy, coordinate
    Jphi = np.zeros((9, 9))
    for j in range(9):
        qc = q.astype(complex)
        qc[j] += 1j * h
        _, com, phi = kinematics(qc, np.cos, np.sin, np.pi)
        J[:, :, j] = np.imag(np.array(com)) / h
        Jphi[:, j] = np.imag(np.array(phi)) / h
    return (np.einsum("k,kai,kaj->ij", np.asarray(m), J, J)
            + np.einsum("k,ki,kj->ij", np.asarray(INERTIA), Jphi, Jphi))


def fail(msg):
    sys.stderr.write("derive_dynamics.py: CHECK FAILED: " + msg + "\n")
    sys.exit(1)


def sanity_checks(f):
    m = NOMINAL_MASS
    # Upright table of conventions.md, the anchor of the whole angle reconstruction.
    table = [(0.0, 0.0), (-0.0368, 0.1012), (-0.0868, 0.1012), (-0.0872, 0.6032), (-0.0876, 1.0342),
             (-0.0876, 1.0342), (-0.0872, 0.6032), (-0.0868, 0.1012), (-0.0368, 0.1012), (0.0, 0.0)]
    pts = np.array(f["points"](UPRIGHT), dtype=float)
    err = np.max(np.abs(pts - np.array(table)))
    if err > 1e-3:
        fail("upright points differ from conventions.md by %.3g m" % err)
    com = np.array(f["com"](UPRIGHT), dtype=float)
    ctot = (np.array(m)[:, None] * com).sum(axis=0) / sum(m)
    if np.max(np.abs(ctot - np.array([-0.087, 1.068]))) > 1e-3:
        fail("upright centre of mass %s is not about (-0.087, 1.068)" % ctot)

    rng = np.random.default_rng(12345)  # separate stream: the checks must not shift the cases
    q = np.array(UPRIGHT) + rng.uniform(-0.6, 0.6, 9)
    qd = rng.uniform(-2, 2, 9)
    M = np.array(f["M"](q, m), dtype=float)
    Mn = numeric_mass(q, m)
    if np.max(np.abs(M - Mn)) > 1e-10 * np.max(np.abs(M)):
        fail("symbolic M differs from numeric-kinematics M by %.3g" % np.max(np.abs(M - Mn)))

    # C by finite differences of the numeric T = qd' Mn qd / 2, independent of the symbolic
    # Jacobian and diff: with qdd = 0, d/dt(dT/dqd) is the derivative of Mn(q + s qd) qd in s.
    h = 1e-5
    T_num = lambda qq: 0.5 * qd @ numeric_mass(qq, m) @ qd
    ddt = (numeric_mass(q + h * qd, m) @ qd - numeric_mass(q - h * qd, m) @ qd) / (2 * h)
    dTdq = np.array([(T_num(q + h * e) - T_num(q - h * e)) / (2 * h) for e in np.eye(9)])
    C_fd = ddt - dTdq
    C = np.array(f["C"](q, qd, m), dtype=float).ravel()
    if np.max(np.abs(C - C_fd)) > 1e-6 * max(1.0, np.max(np.abs(C))):
        fail("C differs from finite-difference Lagrange by %.3g" % np.max(np.abs(C - C_fd)))

    # G by finite differences of V = sum m g y.
    Vn = lambda qq: float(f["V"](qq, m, GRAVITY))
    G_fd = np.array([(Vn(q + h * e) - Vn(q - h * e)) / (2 * h) for e in np.eye(9)])
    G = np.array(f["G"](q, m, GRAVITY), dtype=float).ravel()
    if np.max(np.abs(G - G_fd)) > 1e-6 * max(1.0, np.max(np.abs(G))):
        fail("G differs from finite differences of V by %.3g" % np.max(np.abs(G - G_fd)))

    # Stance exchange of conventions.md: reading the same posture from the other toe must give
    # the same points in reverse order, shifted so the new pivot is the origin.
    pts = np.array(f["points"](q), dtype=float)
    phi = absolute_angles(q, np.pi)
    qs = [phi[8] + np.pi, q[8], q[7], -q[6], -q[5], -q[4], -q[3], q[2], q[1]]
    pts_s = np.array(f["points"](qs), dtype=float)
    expect = (pts - pts[9])[[9, 8, 7, 6, 5, 4, 3, 2, 1, 0]]
    if np.max(np.abs(pts_s - expect)) > 1e-12:
        fail("stance-exchange map of conventions.md does not reproduce the posture")
    return np.max(np.abs(C - C_fd)), np.max(np.abs(M - Mn))


def make_case(f, label, stance, kind, t, physical, q, qd):
    mc = chain_masses(physical, stance)
    M = np.array(f["M"](q, mc), dtype=float)
    if np.max(np.abs(M - M.T)) > 1e-12 * np.max(np.abs(M)):
        fail(label + ": M not symmetric")
    if min(mc) > 0 and np.min(np.linalg.eigvalsh(M)) <= 0:
        fail(label + ": M not positive definite with positive masses")
    C = np.array(f["C"](q, qd, mc), dtype=float).ravel()
    G = np.array(f["G"](q, mc, GRAVITY), dtype=float).ravel()
    T = float(f["T"](q, qd, mc))
    if abs(T - 0.5 * qd @ M @ qd) > 1e-10 * max(1.0, abs(T)):
        fail(label + ": T != qdot' M qdot / 2")
    return {
        "label": label, "stance": stance, "masses_kind": kind, "t": float(t),
        "masses_by_physical_link": [float(x) for x in physical],
        "masses_by_chain_position": [float(x) for x in mc],
        "q": [float(x) for x in q], "qdot": [float(x) for x in qd],
        "M": M.tolist(), "C": C.tolist(), "G": G.tolist(),
        "points": np.array(f["points"](q), dtype=float).tolist(),
        "com": np.array(f["com"](q), dtype=float).tolist(),
        "kinetic_energy": T, "potential_energy": float(f["V"](q, mc, GRAVITY)),
    }


def build_cases(f):
    rng = np.random.default_rng(SEED)

    def state():
        return np.array(UPRIGHT) + rng.uniform(-0.6, 0.6, 9), rng.uniform(-2.0, 2.0, 9)

    cases = []
    for stance in ("right", "left"):  # one stream: left-stance states follow the right ones
        for i in range(24):
            q, qd = state()
            cases.append(make_case(f, "nominal-%s-%02d" % (stance, i), stance, "nominal", 0.0, NOMINAL_MASS, q, qd))
    for t in (0.3, 0.9, 1.4, 2.0):
        for stance in ("right", "left"):
            for i in range(6):
                q, qd = state()
                cases.append(make_case(f, "actual-t%.1f-%s-%02d" % (t, stance, i), stance, "actual", t,
                                       actual_masses(t), q, qd))
    for stance in ("right", "left"):
        cases.append(make_case(f, "upright-rest-%s" % stance, stance, "nominal", 0.0, NOMINAL_MASS,
                               np.array(UPRIGHT), np.zeros(9)))
    return cases


def compare(a, b, path="root"):
    """Recursive comparison; numbers to 1e-12 (absolute, or relative for large entries)."""
    if isinstance(a, dict):
        if not isinstance(b, dict) or set(a) != set(b):
            return ["%s: keys differ" % path]
        return [e for k in a for e in compare(a[k], b[k], path + "." + k)]
    if isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            return ["%s: lengths differ" % path]
        return [e for i, (x, y) in enumerate(zip(a, b)) for e in compare(x, y, "%s[%d]" % (path, i))]
    if isinstance(a, (int, float)) and not isinstance(a, bool):
        if not isinstance(b, (int, float)) or abs(a - b) > 1e-12 * max(1.0, abs(a), abs(b)):
            return ["%s: %r vs %r" % (path, a, b)]
        return []
    return [] if a == b else ["%s: %r vs %r" % (path, a, b)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(REPO_ROOT, DEFAULT_OUT))
    ap.add_argument("--check", metavar="FILE", help="recompute and compare to FILE instead of writing")
    args = ap.parse_args()

    t0 = time.time()
    f = derive()
    t1 = time.time()
    c_err, m_err = sanity_checks(f)
    doc = {
        "generator": GENERATOR,
        "regenerate": "/usr/bin/python3 tests/symbolic/derive_dynamics.py --out tests/fixtures/symbolic_dynamics.json",
        "seed": SEED, "gravity": GRAVITY, "cases": build_cases(f),
    }
    t2 = time.time()
    print("derivation %.1f s, checks+cases %.1f s; %d cases; max |C - C_fd| = %.2e, max |M - M_num| = %.2e"
          % (t1 - t0, t2 - t1, len(doc["cases"]), c_err, m_err))

    if args.check:
        with open(args.check) as fh:
            old = json.load(fh)
        errs = compare(doc, old)
        if errs:
            sys.stderr.write("MISMATCH against %s (%d entries); first ones:\n  %s\n"
                             % (args.check, len(errs), "\n  ".join(errs[:10])))
            sys.exit(1)
        print("check OK: %s matches to 1e-12" % args.check)
        return
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump(doc, fh, indent=1)  # json writes floats with repr: shortest exact round-trip
        fh.write("\n")
    print("wrote %s" % args.out)


if __name__ == "__main__":
    main()
