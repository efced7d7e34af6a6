"""Pinocchio's floating-base derivatives for the samples of `<robot>.json`.

Run with Pinocchio 4.1 (e.g. the venv of `shared/peers/pinocchio/run.sh`), from the
repository's root:  python tests/oracle/floating/make_derivatives.py
Writes `tests/oracle/floating/<robot>.derivatives.json`: per sample (the first 5),
`computeRNEADerivatives(q, qd, qdd)` -> `drnea_dq`, `drnea_dv` and
`computeABADerivatives(q, qd, aba_tau)` -> `daba_dq`, `daba_dv`, `minv`, all nv x nv
row-major lists of rows, derivatives in q's tangent (Pinocchio's convention); each
checked against central differences along `pin.integrate` (relative 1e-6).
"""
import json
import numpy as np
import pinocchio as pin

SAMPLES = 5


def differences(f, model, q, x, wrt):
    eps, cols = 1e-6, []
    for c in range(model.nv):
        e = np.zeros(model.nv)
        e[c] = eps
        if wrt == "q":
            plus, minus = f(pin.integrate(model, q, e), x), f(pin.integrate(model, q, -e), x)
        else:
            plus, minus = f(q, x + e), f(q, x - e)
        cols.append((plus - minus) / (2 * eps))
    return np.array(cols).T


def main():
    for robot in ["anymal_c", "g1"]:
        oracle = json.load(open(f"tests/oracle/floating/{robot}.json"))
        model = pin.buildModelFromUrdf(f"tests/data/{robot}.urdf", pin.JointModelFreeFlyer())
        assert [model.names[i] for i in range(2, model.njoints)] == oracle["joint_names"]
        data = model.createData()
        out = []
        for s in oracle["samples"][:SAMPLES]:
            q, v, a, tau = (np.array(s[k]) for k in ["q", "qd", "qdd", "aba_tau"])
            dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
            dq, dv = dq.copy(), dv.copy()
            ddq, ddv, minv = pin.computeABADerivatives(model, data, q, v, tau)
            ddq, ddv, minv = ddq.copy(), ddv.copy(), np.array(minv)
            minv = np.triu(minv) + np.triu(minv, 1).T
            rnea = lambda q, v: pin.rnea(model, model.createData(), q, v, a)
            aba = lambda q, v: pin.aba(model, model.createData(), q, v, tau)
            for got, f, x, wrt in [(dq, rnea, v, "q"), (dv, rnea, v, "v"), (ddq, aba, v, "q"), (ddv, aba, v, "v")]:
                fd = differences(lambda q, x: f(q, x), model, q, x, wrt)
                assert np.abs(got - fd).max() <= 1e-6 * max(1.0, np.abs(got).max()), (robot, wrt)
            out.append({k: m.tolist() for k, m in
                        [("drnea_dq", dq), ("drnea_dv", dv), ("daba_dq", ddq), ("daba_dv", ddv), ("minv", minv)]})
        meta = {"robot": robot, "generator": f"tests/oracle/floating/make_derivatives.py, Pinocchio {pin.__version__}",
                "samples": out}
        json.dump(meta, open(f"tests/oracle/floating/{robot}.derivatives.json", "w"))
        print(robot, len(out), "samples")


main()
