"""IPOPT (through cyipopt, an optional dependency) on a ``tailsit.TransitionNlp``."""
import numpy as np


def ipopt_problem(nlp, on_iteration=None):
    """A ``cyipopt.Problem`` of a ``tailsit.TransitionNlp``: exact gradient, sparse
    Jacobian and exact Hessian of the Lagrangian, equalities ``c = 0`` and inequalities
    ``g >= 0`` as constraint bounds, infinite variable bounds as +-1e20. Options are the
    caller's (``add_option``; ``hessian_approximation = "limited-memory"`` for L-BFGS).
    ``on_iteration`` is called after every IPOPT iteration."""
    try:
        import cyipopt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("tailsit.ipopt_problem needs cyipopt: pip install cyipopt-wheels") from e

    rows, cols = nlp.jacobian_structure()
    hrows, hcols = nlp.hessian_structure()
    lo, hi = nlp.bounds()

    class _Problem:
        def intermediate(self, *args):
            if on_iteration is not None:
                on_iteration()

        def objective(self, x):
            return nlp.objective(x)

        def gradient(self, x):
            return nlp.gradient(x)

        def constraints(self, x):
            return np.concatenate(nlp.constraints(x))

        def jacobian(self, x):
            return nlp.jacobian_values(x)

        def jacobianstructure(self):
            return (rows, cols)

        def hessianstructure(self):
            return (hrows, hcols)

        def hessian(self, x, lagrange, obj_factor):
            return nlp.hessian_values(x, lagrange, obj_factor)

    m = nlp.m_eq + nlp.m_ineq
    cl = np.zeros(m)
    cu = np.concatenate([np.zeros(nlp.m_eq), np.full(nlp.m_ineq, 1e20)])
    lb = np.where(np.isfinite(lo), lo, -1e20)
    ub = np.where(np.isfinite(hi), hi, 1e20)
    return cyipopt.Problem(n=nlp.n, m=m, problem_obj=_Problem(), lb=lb, ub=ub, cl=cl, cu=cu)
