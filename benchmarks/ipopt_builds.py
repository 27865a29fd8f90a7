"""Diagnostic: the same NLP through two Ipopt builds (not part of `make bench`).

The ``cyipopt-wheels`` wheel (hvacsim's declared dependency) bundles Ipopt 3.14.11 /
MUMPS 5.5.1 / OpenBLAS 0.3.15; CasADi 3.8.2 ships its own Ipopt 3.14.19 / MUMPS 5.8.2,
against which `make install` builds the cyipopt that hvacsim then uses, installed in place
of cyipopt-wheels' own. This script therefore needs an environment that has cyipopt-wheels'
own build (e.g. a venv with `pip install -e . casadi==3.8.2` and no `make install`), and
refuses to run where the imported cyipopt is CasADi's Ipopt. It takes the paper day's
step-0 problem as the CasADi peer writes it (benchmarks/peers.py), and solves it cold,
with the same options, through

- CasADi's ``nlpsol`` (its Ipopt build), and
- cyipopt-wheels' build, with CasADi's compiled functions as callbacks,

so that the NLP, the derivatives and the start are identical and only the Ipopt/MUMPS
build differs. It prints the iterations and the time inside Ipopt without the callbacks,
the best of ``--reps`` solves each. Usage: ``python benchmarks/ipopt_builds.py``.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    import casadi as ca
    import cyipopt

    if tuple(cyipopt.IPOPT_VERSION) != (3, 14, 11):
        print(
            f"cyipopt here runs Ipopt {'.'.join(map(str, cyipopt.IPOPT_VERSION))}, not "
            "cyipopt-wheels' own 3.14.11: run this in an environment without `make install`'s "
            "build (see the docstring)"
        )
        return 2

    from benchmarks.peers import CasadiEMPC
    from hvacsim.mpc.solver import ensure_pynumero
    from hvacsim.scenario import load_scenario
    from hvacsim.simulate import ClosedLoop

    ensure_pynumero()
    loop = ClosedLoop(load_scenario(ROOT / "scenarios" / "paper-occupancy-2.yaml"))
    data = loop.forecast()
    peer = CasadiEMPC(loop.structure, warm="none")
    nlp_fn = peer.solver
    temps0 = peer.estimator.estimate(data)  # the measured node temperatures
    p = peer._params(data, temps0)
    W, nb = peer.W, peer.nb
    lbx, ubx = np.tile(peer.lbx_blk, W), np.tile(peer.ubx_blk, W)
    ubx[peer.i_curt :: nb] = data.pv_kw
    x0 = peer._cold(data, temps0)
    opts = {"tol": 1e-8}

    # 1. CasADi's Ipopt
    best_ca, it_ca, f_ca = np.inf, None, None
    for _ in range(args.reps):
        r = nlp_fn(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=peer.lbg, ubg=peer.ubg)
        st = nlp_fn.stats()
        cb = sum(v for k, v in st.items() if k.startswith("t_wall_nlp_"))
        best_ca = min(best_ca, st["t_wall_total"] - cb)
        it_ca, f_ca = st["iter_count"], float(r["f"])

    # 2. the same functions through cyipopt (hvacsim's Ipopt build)
    fg = nlp_fn.oracle()  # (x, p) -> (f, g) of the peer's NLP
    x = ca.SX.sym("x", fg.size1_in(0))
    lam = ca.SX.sym("lam", fg.size1_out(1))
    sigma = ca.SX.sym("sigma")
    f_expr, g_expr = fg(x, p)[0], fg(x, p)[1]
    grad = ca.Function("grad", [x], [ca.gradient(f_expr, x)])
    jac_expr = ca.jacobian(g_expr, x)
    jac = ca.Function("jac_g", [x], [jac_expr])
    hess_expr = ca.tril(ca.hessian(sigma * f_expr + ca.dot(lam, g_expr), x)[0])
    hess = ca.Function("hess_l", [x, lam, sigma], [hess_expr])
    f_fun = ca.Function("f", [x], [f_expr])
    g_fun = ca.Function("g", [x], [g_expr])
    jr, jc = jac_expr.sparsity().get_triplet()
    hr, hc = hess_expr.sparsity().get_triplet()

    class Prob:
        cb = 0.0
        iterations = 0

        def intermediate(self, alg_mod, iter_count, *rest):
            Prob.iterations = int(iter_count)
            return True

        def _t(self, fn):
            t = time.perf_counter()
            out = fn()
            Prob.cb += time.perf_counter() - t
            return out

        def objective(self, v):
            return self._t(lambda: float(f_fun(v)))

        def gradient(self, v):
            return self._t(lambda: np.asarray(grad(v)).ravel())

        def constraints(self, v):
            return self._t(lambda: np.asarray(g_fun(v)).ravel())

        def jacobianstructure(self):
            return np.array(jr), np.array(jc)

        def jacobian(self, v):
            return self._t(lambda: np.asarray(jac(v).nonzeros()))

        def hessianstructure(self):
            return np.array(hr), np.array(hc)

        def hessian(self, v, lagrange, obj_factor):
            return self._t(lambda: np.asarray(hess(v, lagrange, obj_factor).nonzeros()))

    best_cy, it_cy, f_cy = np.inf, None, None
    for _ in range(args.reps):
        prob = cyipopt.Problem(
            n=len(x0),
            m=len(peer.lbg),
            problem_obj=Prob(),
            lb=lbx,
            ub=ubx,
            cl=peer.lbg,
            cu=peer.ubg,
        )
        for k, v in {**opts, "print_level": 0, "sb": "yes"}.items():
            prob.add_option(k, v)
        Prob.cb = 0.0
        t = time.perf_counter()
        sol, info = prob.solve(x0)
        best_cy = min(best_cy, time.perf_counter() - t - Prob.cb)
        it_cy, f_cy = Prob.iterations, float(info["obj_val"])

    print("same NLP (the CasADi peer's step 0 of the paper day), cold start, tol 1e-8")
    print(f"  CasADi's Ipopt : {it_ca} iterations, Ipopt's own {1000 * best_ca:.1f} ms, f {f_ca!r}")
    version = ".".join(map(str, cyipopt.IPOPT_VERSION))
    print(
        f"  cyipopt {version}: {it_cy} iterations, Ipopt's own {1000 * best_cy:.1f} ms, f {f_cy!r}"
    )
    print(f"  ratio cyipopt / CasADi: {best_cy / best_ca:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
