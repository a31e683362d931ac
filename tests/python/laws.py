"""Control laws written in Python that the tests and the benchmark run (docs/python.md shows the
first): computed torque on the actuated joints with a passive stance contact, and a PD law."""
import numpy as np


class ComputedTorque:
    """The actuated joints follow the reference with e'' + kd e' + kp e = 0; joint 0 (the passive
    stance contact) gets no torque and moves as row 0 of M u + h = tau with tau_0 = 0 lets it
    (eq. 37). With RABBIT's gains (controllers/gains/rabbit.toml) it is the built-in `ctc`."""

    def __init__(self, kp=10000.0, kd=200.0):
        self.kp, self.kd = kp, kd
        self.resets = []

    def reset(self, model, first_run):
        self.model = model
        self.resets.append((first_run, model.stance))

    def compute(self, t, q, qdot, ref):
        terms = self.model.terms(q, qdot)
        M, h = terms["M"], terms["C"] + terms["G"] + terms["F"]
        u = np.empty(len(q))
        u[1:] = ref.qddot[1:] + self.kd * (ref.qdot[1:] - qdot[1:]) + self.kp * (ref.q[1:] - q[1:])
        u[0] = -(M[0, 1:] @ u[1:] + h[0]) / M[0, 0]
        tau = M @ u + h
        tau[0] = 0.0
        return tau


class ProportionalDerivative:
    """tau = kp e + kd e' on the actuated joints (no model): the cheapest useful law."""

    def __init__(self, kp=300.0, kd=20.0):
        self.kp, self.kd = kp, kd

    def compute(self, t, q, qdot, ref):
        tau = self.kp * (ref.q - q) + self.kd * (ref.qdot - qdot)
        tau[0] = 0.0
        return tau
