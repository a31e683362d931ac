"""A script written against biped's type stubs (experiments/python/biped.pyi): mypy --strict must
accept it (tests/python/test_stubs.py)."""
import numpy as np
import numpy.typing as npt

import biped


class ProportionalDerivative:
    def __init__(self) -> None:
        self.dof = 0

    def reset(self, model: biped.NominalModel, first_run: bool) -> None:
        self.dof = model.dof

    def compute(self, t: float, q: npt.NDArray[np.float64], qdot: npt.NDArray[np.float64],
                reference: biped.Reference) -> npt.NDArray[np.float64]:
        tau: npt.NDArray[np.float64] = 300.0 * (reference.q - q) + 20.0 * (reference.qdot - qdot)
        tau[0] = 0.0
        return tau


def main() -> None:
    robot = biped.Robot("rabbit")
    terms = robot.nominal(np.zeros(robot.dof))
    mass_matrix: npt.NDArray[np.float64] = terms["M"]
    run: biped.Run = biped.simulate("rabbit_walk", {"gait.steps": 1}, controller=ProportionalDerivative())
    q: npt.NDArray[np.float64] = run.arrays["q"]
    sim = biped.Simulation("rabbit_walk", ["gait.steps=1"], controller="ctc")
    while sim.step(10):
        t: float = sim.t
    sim.step(tau=[0.0, 1.0, 0.0, 0.0, 0.0])
    rows = biped.read_sweep("out")
    print(mass_matrix.shape, q.shape, t, run.status, sim.result().summary["samples"], len(rows))


if __name__ == "__main__":
    main()
