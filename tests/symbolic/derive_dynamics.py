#!/usr/bin/python3
"""Independent symbolic reference for the dynamics of every robot file (biped/robots/*.toml).

For each robot the script reads the TOML file itself (links with their frames, [[joints]] in
coordinate order with parent / child / at / sign / offset, contacts, mirror), builds the absolute
position of every link's centre of mass from the joint tree with plain rotation matrices and the
file's angle convention

    phi_child = phi_parent + sign * q + offset          (phi_ground = 0, angles CCW from +x)
    origin_child = origin_parent + R(phi_parent) at,    point = origin + R(phi) point_in_frame,

forms the Lagrangian L = T - V in the coordinates q with symbolic masses, and derives M(q),
C(q, qdot) and G(q) with SymPy. Each drive's reflected rotor inertia a_j = gear_ratio^2 *
rotor_inertia (MuJoCo's armature, docs/model.md) adds 1/2 a_j qdot_j^2 to T. Numeric fixtures are written for both stances, nominal and
actual masses. Nothing here reads the C++ code or its coefficient matrices: the point is a
second, independent derivation of the same model from the same file.

Left stance (the stance that is not the file's reference tree): the same tree with each link
replaced by its mirror image, so position p keeps the geometry, inertia and nominal mass of the
reference tree's link p and carries the actual mass of physical link mirror[p], and its joint the
rotor of the physical joint between mirror[parent(p)] and mirror[p]. A sanity check
verifies that reading: it reconstructs, from a posture of the reference tree, the coordinates of
the mirrored tree that put every identified physical point (joints, centres of mass, contacts)
in the same place, and compares the energies.

Regenerate all fixtures (one file per robot, tests/fixtures/symbolic_dynamics_<robot>.json):

    /usr/bin/python3 tests/symbolic/derive_dynamics.py

and re-derive and compare with the files in place (exit status 1 on a mismatch):

    /usr/bin/python3 tests/symbolic/derive_dynamics.py --check

One robot: --robot biped/robots/rabbit.toml [--out FILE | --check FILE].

Equation of motion convention: M(q) qdd + C(q, qdot) + G(q) = tau, where C holds every
velocity-product term (C = Mdot qdot - dT/dq) and G = dV/dq.
"""
import argparse
import ast
import glob
import json
import math
import os
import sys
import time
import tomllib

import numpy as np
import sympy as sp

SEED = 20240613
REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GENERATOR = "tests/symbolic/derive_dynamics.py"
ROBOT_DIR = "biped/robots"
FIXTURE_PATTERN = "tests/fixtures/symbolic_dynamics_%s.json"
TIME = sp.Symbol("t")
STANCES = ("right", "left")

# The centre of the random states of each robot, also a fixture state at rest. It should not
# put every link on one vertical line: there G vanishes to round-off and has no relative accuracy.
# A robot without an entry here uses its file's `standing_posture`, or else q0 = 1.75 and every
# joint angle 0.2 (any posture is a valid fixture state).
REFERENCE_POSTURE = {
    # The paper's initial vector, the upright stance of docs/model.md.
    "nine_link": [1.92, 1.92, 1.57, 0.0, 0.0, 0.0, 0.0, 1.57, 1.92],
    # A step: stance tibia leaning back 10 degrees, knees bent, swing leg forward.
    "rabbit": [1.75, -0.35, 0.25, 0.45, -0.3],
}

# Anchors of the reading of each file at an upright posture ("q"), written from the sources and
# not from the file: joint points (coordinate order) then the swing contact, and the whole robot's
# centre of mass, to 1e-3 m.
ANCHORS = {
    # docs/model.md, "Conventions": the upright table of the paper's initial vector.
    "nine_link": {
        "q": [1.92, 1.92, 1.57, 0.0, 0.0, 0.0, 0.0, 1.57, 1.92],
        "points": [(0.0, 0.0), (-0.0368, 0.1012), (-0.0868, 0.1012), (-0.0872, 0.6032), (-0.0876, 1.0342),
                   (-0.0876, 1.0342), (-0.0872, 0.6032), (-0.0868, 0.1012), (-0.0368, 0.1012), (0.0, 0.0)],
        "com": (-0.087, 1.068),
    },
    # Westervelt et al. 2003, Table I, standing straight on a vertical line: knees at 0.4 m, hip
    # at 0.8 m; centres of mass tibia 0.24 m below the knee, femur 0.11 m below the hip, torso
    # 0.24 m above the hip: (2*3.2*0.16 + 2*6.8*0.69 + 12*1.04) / 32 = 0.71525 m.
    "rabbit": {
        "q": [math.pi / 2, 0.0, 0.0, 0.0, 0.0],  # stance tibia vertical, every joint straight
        "points": [(0.0, 0.0), (0.0, 0.4), (0.0, 0.8), (0.0, 0.8), (0.0, 0.4), (0.0, 0.0)],
        "com": (0.0, 0.71525),
        "coms": [(0.0, 0.16), (0.0, 0.69), (0.0, 1.04), (0.0, 0.69), (0.0, 0.16)],
    },
}


def fail(msg):
    sys.stderr.write("derive_dynamics.py: CHECK FAILED: " + msg + "\n")
    sys.exit(1)


# ---------------------------------------------------------------------------------------------
# Reading the robot file
# ---------------------------------------------------------------------------------------------

class FileError(Exception):
    pass


# The expression syntax of the robot files (muParser): numbers, t, _pi, _e, + - * / ^ and a few
# functions. Evaluated to exact SymPy expressions by walking Python's syntax tree: no eval().
_FUNCTIONS = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "asin": sp.asin, "acos": sp.acos, "atan": sp.atan,
    "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh, "exp": sp.exp, "log": sp.log, "ln": sp.log,
    "log10": lambda x: sp.log(x, 10), "log2": lambda x: sp.log(x, 2), "sqrt": sp.sqrt, "abs": sp.Abs,
    "sign": sp.sign, "min": sp.Min, "max": sp.Max,
}
_NAMES = {"_pi": sp.pi, "_e": sp.E, "t": TIME}
_BINARY = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
           ast.Div: lambda a, b: a / b, ast.Pow: lambda a, b: a ** b}


def _number(x):
    # Decimal literals are taken exactly (0.1077 -> 1077/10000), so that "0.4 - 0.24" is 4/25.
    return sp.Integer(x) if isinstance(x, int) else sp.Rational(repr(float(x)))


def _walk(node, text):
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return _number(node.value)
    if isinstance(node, ast.Name) and node.id in _NAMES:
        return _NAMES[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _walk(node.operand, text)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        return _BINARY[type(node.op)](_walk(node.left, text), _walk(node.right, text))
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS
            and not node.keywords and node.args):
        return _FUNCTIONS[node.func.id](*[_walk(a, text) for a in node.args])
    raise FileError("expression '%s': unsupported element %s" % (text, ast.dump(node)))


def expression(value, key, allow_t=False):
    """A number or an expression string of the robot file as an exact SymPy expression."""
    if isinstance(value, bool):
        raise FileError("%s: must be a number or an expression, got a boolean" % key)
    if isinstance(value, (int, float)):
        return _number(value)
    if not isinstance(value, str):
        raise FileError("%s: must be a number or an expression string" % key)
    try:
        tree = ast.parse(value.replace("^", "**"), mode="eval")
    except SyntaxError as e:
        raise FileError("%s: '%s' does not parse: %s" % (key, value, e))
    expr = sp.sympify(_walk(tree.body, value))
    if not allow_t and expr.free_symbols:
        raise FileError("%s: '%s' must be a constant" % (key, value))
    return expr


def point(value, key):
    if value is None:
        return (sp.Integer(0), sp.Integer(0))
    if not isinstance(value, list) or len(value) != 2:
        raise FileError("%s: must be a point [x, y]" % key)
    return (expression(value[0], key + "[0]"), expression(value[1], key + "[1]"))


class Robot:
    """The parts of a robot file that define its mechanics, in coordinate order: link i is the
    child of joint i (the order the file's [[joints]] list their children)."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        self.relpath = os.path.relpath(self.path, REPO_ROOT)
        with open(self.path, "rb") as fh:
            doc = tomllib.load(fh)
        self.name = doc.get("name", os.path.splitext(os.path.basename(path))[0])
        self.gravity = expression(doc.get("gravity", 9.81), "gravity")
        standing = doc.get("standing_posture")
        self.standing_posture = None if standing is None else [
            float(expression(v, "standing_posture[%d]" % i)) for i, v in enumerate(standing)]
        links = doc["links"]
        joints = doc["joints"]
        if len(joints) != len(links):
            raise FileError("%d joints for %d links" % (len(joints), len(links)))
        self.n = len(joints)
        self.link_names, self.joint_names = [], []
        self.parent, self.at, self.sign, self.offset = [], [], [], []
        self.length, self.com, self.inertia, self.mass_nominal, self.mass_actual = [], [], [], [], []
        self.armature = []  # by joint of the file: gear_ratio^2 * rotor_inertia, kg m^2
        for i, j in enumerate(joints):
            key = "joints[%d]" % i
            child = j["child"]
            if child in self.link_names:
                raise FileError("%s.child: %s has two joints" % (key, child))
            if i == 0:
                if j["parent"] != "ground":
                    raise FileError("%s.parent: the first joint hangs on the ground" % key)
                parent = -1
            else:
                if j["parent"] not in self.link_names:
                    raise FileError("%s.parent: %s is not the child of an earlier joint" % (key, j["parent"]))
                parent = self.link_names.index(j["parent"])
            sign = expression(j.get("sign", 1), key + ".sign")
            if sign not in (1, -1):
                raise FileError("%s.sign: must be 1 or -1" % key)
            self.link_names.append(child)
            self.joint_names.append(j["name"])
            self.parent.append(parent)
            self.at.append(point(j.get("at"), key + ".at"))
            self.sign.append(sign)
            self.offset.append(expression(j.get("offset", 0), key + ".offset"))
            self.armature.append(expression(j.get("gear_ratio", 1), key + ".gear_ratio") ** 2
                                 * expression(j.get("rotor_inertia", 0), key + ".rotor_inertia"))
            lk = links[child]
            lkey = "links." + child
            self.length.append(expression(lk["length"], lkey + ".length"))
            self.com.append(point(lk["com"], lkey + ".com"))
            self.inertia.append(expression(lk["inertia"], lkey + ".inertia"))
            self.mass_nominal.append(expression(lk["mass_nominal"], lkey + ".mass_nominal"))
            self.mass_actual.append(expression(lk["mass_actual"], lkey + ".mass_actual", allow_t=True))
        if set(self.link_names) != set(links):
            raise FileError("links without a joint: %s" % sorted(set(links) - set(self.link_names)))
        # Contacts: the reference stance is the leg whose contact is the tree's root.
        self.contact = {}
        for leg in STANCES:
            c = doc["contacts"][leg]
            self.contact[leg] = (self.link_names.index(c["link"]), point(c.get("at"), "contacts.%s.at" % leg))
        roots = [leg for leg in STANCES if self.contact[leg][0] == 0 and all(v == 0 for v in self.contact[leg][1])]
        if len(roots) != 1:
            raise FileError("contacts: exactly one leg's contact must be the origin of link %s" % self.link_names[0])
        self.reference = roots[0]
        self.other = STANCES[1 - STANCES.index(self.reference)]
        self.mirror = list(range(self.n))
        for a, b in doc.get("mirror", {}).get("links", []):
            ia, ib = self.link_names.index(a), self.link_names.index(b)
            self.mirror[ia], self.mirror[ib] = ib, ia
        self.children = [[c for c in range(self.n) if self.parent[c] == p] for p in range(self.n)]
        self._actual = [sp.lambdify(TIME, e, "math") for e in self.mass_actual]

    def nominal_masses(self):
        """By physical link (description order), kg."""
        return [float(m) for m in self.mass_nominal]

    def actual_masses(self, t):
        return [float(f(t)) for f in self._actual]

    def masses_in_tree(self, physical, stance):
        """Masses by tree position: position p of the mirrored tree carries physical link mirror[p]."""
        return list(physical) if stance == self.reference else [physical[self.mirror[p]] for p in range(self.n)]

    def physical_joint(self, p):
        """The joint of the file at position p of the mirrored tree: the one between the physical
        links mirror[parent(p)] and mirror[p] (position 0: the contact, joint 0)."""
        if p == 0:
            return 0
        a, b = self.mirror[self.parent[p]], self.mirror[p]
        if self.parent[b] == a:
            return b
        if self.parent[a] == b:
            return a
        fail("%s: mirror pairs %s and %s are not joined" % (self.name, self.link_names[a], self.link_names[b]))

    def armature_in_tree(self, stance):
        """Reflected rotor inertias by tree position, kg m^2: a rotor sits at its physical joint."""
        joints = range(self.n) if stance == self.reference else [self.physical_joint(p) for p in range(self.n)]
        return [float(self.armature[j]) for j in joints]


# ---------------------------------------------------------------------------------------------
# Kinematics and the Lagrangian
# ---------------------------------------------------------------------------------------------

def kinematics(robot, q, cos, sin, num):
    """Absolute link directions, joint points (proximal point of each link), end points (x =
    length in the link frame), centres of mass and the swing contact, of the reference tree.

    Written once over (cos, sin, num) so the SymPy derivation and the numpy cross-checks share
    only this reading of the file; `num` turns the file's exact constants into the backend's
    numbers (identity for SymPy, float for numpy).
    """
    def rotate(a, v):  # R(a) v with R(a) = [[cos a, -sin a], [sin a, cos a]]
        c, s = cos(a), sin(a)
        return (c * num(v[0]) - s * num(v[1]), s * num(v[0]) + c * num(v[1]))

    def add(a, b):
        return (a[0] + b[0], a[1] + b[1])

    phi, joint = [], []
    for i in range(robot.n):
        p = robot.parent[i]
        if p < 0:
            phi_parent, origin = num(sp.Integer(0)), (num(robot.at[i][0]), num(robot.at[i][1]))
        else:
            phi_parent, origin = phi[p], add(joint[p], rotate(phi[p], robot.at[i]))
        phi.append(phi_parent + num(robot.sign[i]) * q[i] + num(robot.offset[i]))
        joint.append(origin)
    end = [add(joint[i], rotate(phi[i], (robot.length[i], sp.Integer(0)))) for i in range(robot.n)]
    com = [add(joint[i], rotate(phi[i], robot.com[i])) for i in range(robot.n)]
    cl, cat = robot.contact[robot.other]
    swing = add(joint[cl], rotate(phi[cl], cat))
    return {"phi": phi, "joints": joint, "ends": end, "coms": com, "swing_contact": swing}


def numpy_kinematics(robot, q):
    return kinematics(robot, q, np.cos, np.sin, float)


def derive(robot):
    """Lagrangian in q -> M, C, G (and T, V, points); returns lambdified numeric functions."""
    n = robot.n
    q = sp.symbols("q0:%d" % n)
    qd = sp.symbols("qd0:%d" % n)
    m = sp.symbols("m0:%d" % n)  # tree-position masses, symbolic: one derivation for all cases
    a = sp.symbols("a0:%d" % n)  # tree-position reflected rotor inertias, likewise
    g = sp.Symbol("g")
    k = kinematics(robot, q, sp.cos, sp.sin, lambda x: x)

    def ddt(expr):  # total time derivative along the trajectory q(t)
        return sum(sp.diff(expr, q[i]) * qd[i] for i in range(n))

    T = sp.Integer(0)
    V = sp.Integer(0)
    for i in range(n):
        (x, y), w = k["coms"][i], ddt(k["phi"][i])
        vx, vy = ddt(x), ddt(y)
        T += sp.Rational(1, 2) * m[i] * (vx ** 2 + vy ** 2) + sp.Rational(1, 2) * robot.inertia[i] * w ** 2
        T += sp.Rational(1, 2) * a[i] * qd[i] ** 2  # the rotor of joint i, turning at gear ratio * qdot_i
        V += m[i] * g * y

    # T is a quadratic form in qdot, so its Hessian in qdot is M(q) exactly.
    M = sp.hessian(T, qd)
    # Lagrange: d/dt(dT/dqd) - dT/dq + dV/dq = tau. With dT/dqd = M qd, the qdd terms are exactly
    # M qdd, and what is left of d/dt(M qd) is Jacobian_q(M qd) qd = Mdot qd.
    p = M * sp.Matrix(qd)
    C = p.jacobian(q) * sp.Matrix(qd) - sp.Matrix([sp.diff(T, qi) for qi in q])
    G = sp.Matrix([sp.diff(V, qi) for qi in q])

    aq, aqd, am, aa = list(q), list(qd), list(m), list(a)
    points = lambda key: sp.lambdify([aq], sp.Matrix(k[key]), "numpy")
    return {
        "M": sp.lambdify([aq, am, aa], M, "numpy", cse=True),
        "C": sp.lambdify([aq, aqd, am], C, "numpy", cse=True),  # constant rotor inertias: no velocity terms
        "G": sp.lambdify([aq, am, g], G, "numpy", cse=True),
        "T": sp.lambdify([aq, aqd, am, aa], T, "numpy", cse=True),
        "V": sp.lambdify([aq, am, g], V, "numpy", cse=True),
        "joints": points("joints"), "ends": points("ends"), "coms": points("coms"),
        "swing_contact": sp.lambdify([aq], sp.Matrix([k["swing_contact"]]), "numpy"),
    }


def evaluate_points(f, q):
    return {key: np.array(f[key](q), dtype=float).reshape(-1, 2) for key in ("joints", "ends", "coms", "swing_contact")}


# ---------------------------------------------------------------------------------------------
# Sanity checks of the derivation, independent of the C++ code
# ---------------------------------------------------------------------------------------------

def numeric_mass(robot, q, m, armature):
    """M from plain numpy kinematics, sum of m J'J + I w'w plus the reflected rotor inertias on
    the diagonal, with the Jacobians by complex step (exact to round-off), so the finite
    differences below carry only their own error."""
    n = robot.n
    q = np.asarray(q, dtype=float)
    h = 1e-30
    J = np.zeros((n, 2, n))  # link, xy, coordinate
    Jphi = np.zeros((n, n))
    inertia = np.array([float(i) for i in robot.inertia])
    for j in range(n):
        qc = q.astype(complex)
        qc[j] += 1j * h
        k = numpy_kinematics(robot, qc)
        J[:, :, j] = np.imag(np.array(k["coms"])) / h
        Jphi[:, j] = np.imag(np.array(k["phi"])) / h
    return (np.einsum("k,kai,kaj->ij", np.asarray(m), J, J)
            + np.einsum("k,ki,kj->ij", inertia, Jphi, Jphi) + np.diag(armature))


def wrap(a):
    return a - 2 * np.pi * np.ceil((a - np.pi) / (2 * np.pi))  # to (-pi, pi]


def mirrored_coordinates(robot, q):
    """The coordinates of the mirrored tree (the other stance) for the posture q of the
    reference tree, and the shift between the two trees' origins (the new pivot).

    Each position p of the mirrored tree holds physical link mirror[p] with the reference
    geometry of link p. Its link-fixed points with a known physical identity: the proximal joint
    (the physical joint between mirror[parent] and mirror[p]; for p = 0 the reference tree's
    swing contact), the centre of mass (that of mirror[p]), the children's joints, and, on the
    contact link, the reference leg's contact. Returns q', the shift and the pairs (position,
    point in the frame of p, physical point in the reference tree's frame).
    """
    n = robot.n
    ref = numpy_kinematics(robot, q)
    mir = robot.mirror
    cl_ref, cat_ref = robot.contact[robot.reference]
    ref_contact = np.array(ref["joints"][cl_ref]) + np.array(
        [math.cos(ref["phi"][cl_ref]) * float(cat_ref[0]) - math.sin(ref["phi"][cl_ref]) * float(cat_ref[1]),
         math.sin(ref["phi"][cl_ref]) * float(cat_ref[0]) + math.cos(ref["phi"][cl_ref]) * float(cat_ref[1])])
    shift = np.array(ref["swing_contact"])

    def physical_joint(p):  # physical location of the mirrored tree's joint p
        return shift if p == 0 else np.array(ref["joints"][robot.physical_joint(p)])

    pairs = []
    for p in range(n):
        pairs.append((p, (0.0, 0.0), physical_joint(p)))
        pairs.append((p, tuple(float(v) for v in robot.com[p]), np.array(ref["coms"][mir[p]])))
        for c in robot.children[p]:
            pairs.append((p, tuple(float(v) for v in robot.at[c]), physical_joint(c)))
        cl, cat = robot.contact[robot.other]
        if cl == p:
            pairs.append((p, tuple(float(v) for v in cat), ref_contact))
    phi_new = [0.0] * n
    qn = np.zeros(n)
    for p in range(n):
        own = [(loc, phys) for (pp, loc, phys) in pairs if pp == p]
        # The two points furthest apart in the link frame fix the link's direction.
        a, b = max(((x, y) for x in own for y in own),
                   key=lambda xy: math.hypot(xy[0][0][0] - xy[1][0][0], xy[0][0][1] - xy[1][0][1]))
        dloc = np.subtract(b[0], a[0])
        dphys = b[1] - a[1]
        if np.hypot(*dloc) < 1e-6:
            fail("%s: link %s has no two distinct identified points" % (robot.name, robot.link_names[p]))
        phi_new[p] = math.atan2(dphys[1], dphys[0]) - math.atan2(dloc[1], dloc[0])
        parent = 0.0 if robot.parent[p] < 0 else phi_new[robot.parent[p]]
        qn[p] = wrap(float(robot.sign[p]) * (phi_new[p] - parent - float(robot.offset[p])))
    return qn, shift, pairs


def check_mirror(robot, f):
    """The other stance's tree (reference geometry, masses permuted by the mirror map) is the same
    physical robot: a posture read from the other contact puts every identified point where it
    was, and, for a motion that keeps the swing contact at rest, the energies agree with the
    actual masses (which may differ between the legs)."""
    rng = np.random.default_rng(777)
    base = np.array(reference_posture(robot))
    worst_point, worst_energy = 0.0, 0.0
    for trial in range(4):
        q = base + rng.uniform(-0.6, 0.6, robot.n)
        qd = rng.uniform(-2.0, 2.0, robot.n)
        # Kinetic energy is the same in both trees only while the swing contact (the other
        # tree's pivot) is at rest: keep the part of qdot that leaves it still.
        J = np.zeros((2, robot.n))
        for j in range(robot.n):
            qc = q.astype(complex)
            qc[j] += 1e-30j
            J[:, j] = np.imag(np.array(numpy_kinematics(robot, qc)["swing_contact"])) / 1e-30
        qd = qd - J.T @ np.linalg.solve(J @ J.T, J @ qd)
        qn, shift, pairs = mirrored_coordinates(robot, q)
        new = numpy_kinematics(robot, qn)
        for p, loc, phys in pairs:
            c, s = math.cos(new["phi"][p]), math.sin(new["phi"][p])
            x = np.array(new["joints"][p]) + np.array([c * loc[0] - s * loc[1], s * loc[0] + c * loc[1]]) + shift
            worst_point = max(worst_point, float(np.max(np.abs(x - phys))))
        # The new swing contact is the old pivot.
        worst_point = max(worst_point, float(np.max(np.abs(np.array(new["swing_contact"]) + shift))))
        # Velocities: the map is affine (q' = P q + c mod 2 pi), so a difference gives P qdot.
        eps = 1e-4
        qdn = wrap(mirrored_coordinates(robot, q + eps * qd)[0] - qn) / eps
        physical = robot.actual_masses(0.3)
        m_ref = robot.masses_in_tree(physical, robot.reference)
        m_new = robot.masses_in_tree(physical, robot.other)
        g = float(robot.gravity)
        a_ref, a_new = robot.armature_in_tree(robot.reference), robot.armature_in_tree(robot.other)
        T_ref, T_new = float(f["T"](q, qd, m_ref, a_ref)), float(f["T"](qn, qdn, m_new, a_new))
        V_ref, V_new = float(f["V"](q, m_ref, g)), float(f["V"](qn, m_new, g)) + sum(physical) * g * shift[1]
        worst_energy = max(worst_energy, abs(T_new - T_ref) / abs(T_ref), abs(V_new - V_ref) / max(1.0, abs(V_ref)))
    if worst_point > 1e-12:
        fail("%s: the mirrored tree misplaces a physical point by %.3g m" % (robot.name, worst_point))
    if worst_energy > 1e-8:
        fail("%s: the mirrored tree's energy differs by %.3g relative" % (robot.name, worst_energy))
    return worst_point, worst_energy


def check_anchors(robot, f):
    anchor = ANCHORS.get(robot.name)
    if anchor is None:
        print("%s: no anchor table for this robot; anchor check skipped" % robot.name)
        return
    pts = evaluate_points(f, anchor["q"])
    got = np.vstack([pts["joints"], pts["swing_contact"]])
    err = np.max(np.abs(got - np.array(anchor["points"])))
    if err > 1e-3:
        fail("%s: upright points differ from the anchor table by %.3g m" % (robot.name, err))
    m = np.array(robot.nominal_masses())
    ctot = (m[:, None] * pts["coms"]).sum(axis=0) / m.sum()
    if np.max(np.abs(ctot - np.array(anchor["com"]))) > 1e-3:
        fail("%s: upright centre of mass %s is not about %s" % (robot.name, ctot, anchor["com"]))
    if "coms" in anchor and np.max(np.abs(pts["coms"] - np.array(anchor["coms"]))) > 1e-3:
        fail("%s: upright link centres of mass differ from the anchor table" % robot.name)


def sanity_checks(robot, f):
    check_anchors(robot, f)
    m = robot.nominal_masses()
    g = float(robot.gravity)
    n = robot.n
    rng = np.random.default_rng(12345)  # separate stream: the checks must not shift the cases
    q = np.array(reference_posture(robot)) + rng.uniform(-0.6, 0.6, n)
    qd = rng.uniform(-2, 2, n)
    arm = robot.armature_in_tree(robot.reference)
    M = np.array(f["M"](q, m, arm), dtype=float)
    Mn = numeric_mass(robot, q, m, arm)
    m_err = np.max(np.abs(M - Mn))
    if m_err > 1e-10 * np.max(np.abs(M)):
        fail("%s: symbolic M differs from numeric-kinematics M by %.3g" % (robot.name, m_err))

    # C by finite differences of the numeric T = qd' Mn qd / 2, independent of the symbolic
    # Jacobian and diff: with qdd = 0, d/dt(dT/dqd) is the derivative of Mn(q + s qd) qd in s.
    h = 1e-5
    T_num = lambda qq: 0.5 * qd @ numeric_mass(robot, qq, m, arm) @ qd
    ddt = (numeric_mass(robot, q + h * qd, m, arm) @ qd - numeric_mass(robot, q - h * qd, m, arm) @ qd) / (2 * h)
    dTdq = np.array([(T_num(q + h * e) - T_num(q - h * e)) / (2 * h) for e in np.eye(n)])
    C_fd = ddt - dTdq
    C = np.array(f["C"](q, qd, m), dtype=float).ravel()
    c_err = np.max(np.abs(C - C_fd))
    if c_err > 1e-6 * max(1.0, np.max(np.abs(C))):
        fail("%s: C differs from finite-difference Lagrange by %.3g" % (robot.name, c_err))

    # G by finite differences of V = sum m g y of the numeric kinematics.
    Vn = lambda qq: g * float(np.dot(m, np.array(numpy_kinematics(robot, qq)["coms"])[:, 1]))
    G_fd = np.array([(Vn(q + h * e) - Vn(q - h * e)) / (2 * h) for e in np.eye(n)])
    G = np.array(f["G"](q, m, g), dtype=float).ravel()
    if np.max(np.abs(G - G_fd)) > 1e-6 * max(1.0, np.max(np.abs(G))):
        fail("%s: G differs from finite differences of V by %.3g" % (robot.name, np.max(np.abs(G - G_fd))))
    mirror_point, mirror_energy = check_mirror(robot, f)
    return {"C_fd": c_err, "M_num": m_err, "mirror_point": mirror_point, "mirror_energy": mirror_energy}


# ---------------------------------------------------------------------------------------------
# Fixture cases
# ---------------------------------------------------------------------------------------------

def reference_posture(robot):
    if robot.name in REFERENCE_POSTURE:
        q = REFERENCE_POSTURE[robot.name]
        if len(q) != robot.n:
            fail("%s: the reference posture has %d entries for %d coordinates" % (robot.name, len(q), robot.n))
        return list(q)
    if robot.standing_posture is not None:
        return list(robot.standing_posture)
    return [1.75] + [0.2] * (robot.n - 1)


def make_case(robot, f, label, stance, kind, t, physical, q, qd):
    mc = robot.masses_in_tree(physical, stance)
    arm = robot.armature_in_tree(stance)
    g = float(robot.gravity)
    M = np.array(f["M"](q, mc, arm), dtype=float)
    if np.max(np.abs(M - M.T)) > 1e-12 * np.max(np.abs(M)):
        fail(label + ": M not symmetric")
    if min(mc) > 0 and np.min(np.linalg.eigvalsh(M)) <= 0:
        fail(label + ": M not positive definite with positive masses")
    C = np.array(f["C"](q, qd, mc), dtype=float).ravel()
    G = np.array(f["G"](q, mc, g), dtype=float).ravel()
    T = float(f["T"](q, qd, mc, arm))
    scale = sum(abs(m) for m in mc) * g * max(float(v) for v in robot.length)
    if np.max(np.abs(G)) < 1e-6 * scale:
        fail(label + ": G vanishes at this posture (every link vertical?) and has no relative accuracy; "
             "choose another REFERENCE_POSTURE")
    if abs(T - 0.5 * qd @ M @ qd) > 1e-10 * max(1.0, abs(T)):
        fail(label + ": T != qdot' M qdot / 2")
    pts = evaluate_points(f, q)
    return {
        "label": label, "stance": stance, "masses_kind": kind, "t": float(t),
        "masses_by_physical_link": [float(x) for x in physical],
        "masses_by_chain_position": [float(x) for x in mc],
        "armature_by_chain_position": arm,
        "q": [float(x) for x in q], "qdot": [float(x) for x in qd],
        "M": M.tolist(), "C": C.tolist(), "G": G.tolist(),
        "joints": pts["joints"].tolist(), "ends": pts["ends"].tolist(), "coms": pts["coms"].tolist(),
        "swing_contact": pts["swing_contact"][0].tolist(),
        "kinetic_energy": T, "potential_energy": float(f["V"](q, mc, g)),
    }


def build_cases(robot, f):
    """24 random nominal states per stance; actual masses at t = 0.3, 0.9, 1.4, 2.0 with 6
    random states per stance and time; the reference posture at rest per stance. One random
    stream, in this order (for the nine-link robot the states of the former fixture)."""
    n = robot.n
    rng = np.random.default_rng(SEED)
    centre = np.array(reference_posture(robot))

    def state():
        return centre + rng.uniform(-0.6, 0.6, n), rng.uniform(-2.0, 2.0, n)

    stances = (robot.reference, robot.other)
    cases = []
    for stance in stances:
        for i in range(24):
            q, qd = state()
            cases.append(make_case(robot, f, "nominal-%s-%02d" % (stance, i), stance, "nominal", 0.0,
                                   robot.nominal_masses(), q, qd))
    for t in (0.3, 0.9, 1.4, 2.0):
        for stance in stances:
            for i in range(6):
                q, qd = state()
                cases.append(make_case(robot, f, "actual-t%.1f-%s-%02d" % (t, stance, i), stance, "actual", t,
                                       robot.actual_masses(t), q, qd))
    for stance in stances:
        cases.append(make_case(robot, f, "reference-rest-%s" % stance, stance, "nominal", 0.0, robot.nominal_masses(),
                               centre, np.zeros(n)))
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


def fixture_document(robot):
    t0 = time.time()
    f = derive(robot)
    t1 = time.time()
    checks = sanity_checks(robot, f)
    out = FIXTURE_PATTERN % robot.name
    doc = {
        "generator": GENERATOR,
        "regenerate": "/usr/bin/python3 %s --robot %s --out %s" % (GENERATOR, robot.relpath, out),
        "robot": robot.name,
        "robot_file": robot.relpath,
        "dof": robot.n,
        "links": robot.link_names,
        "coordinates": robot.joint_names,
        "mirror": robot.mirror,
        "reference_stance": robot.reference,
        "seed": SEED,
        "gravity": float(robot.gravity),
        "reference_posture": [float(x) for x in reference_posture(robot)],
        "cases": build_cases(robot, f),
    }
    t2 = time.time()
    print("%s (%s, n = %d): derivation %.1f s, checks+cases %.1f s; %d cases; max |C - C_fd| = %.2e, "
          "max |M - M_num| = %.2e; mirrored tree: points %.1e m, energies %.1e"
          % (robot.name, robot.relpath, robot.n, t1 - t0, t2 - t1, len(doc["cases"]), checks["C_fd"],
             checks["M_num"], checks["mirror_point"], checks["mirror_energy"]))
    return doc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robot", action="append", metavar="TOML",
                    help="robot file (repeatable); default: every %s/*.toml" % ROBOT_DIR)
    ap.add_argument("--out", metavar="FILE", help="fixture to write (one robot only); default: %s"
                    % (FIXTURE_PATTERN % "<name>"))
    ap.add_argument("--check", metavar="FILE", nargs="?", const="",
                    help="recompute and compare instead of writing; FILE (one robot only) defaults to the "
                         "robot's fixture")
    args = ap.parse_args()

    paths = args.robot or sorted(glob.glob(os.path.join(REPO_ROOT, ROBOT_DIR, "*.toml")))
    if not paths:
        fail("no robot files")
    if len(paths) > 1 and (args.out or args.check):
        ap.error("--out FILE and --check FILE take one --robot")
    try:
        robots = [Robot(p) for p in paths]
    except (FileError, KeyError, ValueError) as e:
        fail("reading the robot file: %s" % e)
    failed = False
    for robot in robots:
        doc = fixture_document(robot)
        default = os.path.join(REPO_ROOT, FIXTURE_PATTERN % robot.name)
        if args.check is not None:
            target = args.check or default
            with open(target) as fh:
                old = json.load(fh)
            errs = compare(doc, old)
            if errs:
                sys.stderr.write("MISMATCH against %s (%d entries); first ones:\n  %s\n"
                                 % (target, len(errs), "\n  ".join(errs[:10])))
                failed = True
            else:
                print("check OK: %s matches to 1e-12" % target)
            continue
        out = args.out or default
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        with open(out, "w") as fh:
            json.dump(doc, fh, indent=1)  # json writes floats with repr: shortest exact round-trip
            fh.write("\n")
        print("wrote %s" % out)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
