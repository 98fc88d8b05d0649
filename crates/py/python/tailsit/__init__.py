"""tailsit: flight analysis of propeller-driven tail-sitter VTOL UAVs.

Trim envelopes (``trim_grid``, ``trim_envelope``, ``trim_point``), optimal
transitions by SQP (``transition``) and the NLP behind them for other solvers
(``TransitionNlp``; ``ipopt_problem`` hands it to IPOPT), simulation (``simulate``), linear models and modes at trim (``linearize``,
``stability_grid``, ``Vehicle.summary``), closed-loop flight in wind (``fly``,
``wind_limits``), and the models (``Vehicle.forces``,
``Vehicle.propeller``, ``Vehicle.motor``, ``airfoil_coefficients``), and
``write_reference_vehicle`` to start a design of your own from the reference vehicle. SI units;
angles in radians except where a name ends in ``_deg``.

Errors: every exception is a ``TailsitError``; ``VehicleFileError`` for vehicle
files and tables, ``InputError`` for bad arguments, ``SolverError`` for failed
solves and simulations.
"""
from ._tailsit import (  # noqa: F401
    START_FACTORS,
    COARSE_NODES,
    COARSE_ACTIVE_SET_TRIES,
    RETIME_ROUNDS,
    FINE_RETIME_ROUNDS,
    FINE_QP_REFINEMENT_BELOW_KKT,
    SINGLE_QP_ACTIVE_SET_BELOW_KKT,
    InputError,
    SolverError,
    TailsitError,
    TransitionNlp,
    Vehicle,
    VehicleFileError,
    airfoil_coefficients,
    fly,
    linearize,
    simulate,
    stability_grid,
    transition,
    trim_envelope,
    trim_grid,
    trim_point,
    trim_residual,
    wind_limits,
    write_reference_vehicle,
)

from . import study  # noqa: E402,F401  (tailsit.study.run: design studies, Dask)
from .ipopt import ipopt_problem  # noqa: E402,F401  (IPOPT on a TransitionNlp, needs cyipopt)

__all__ = [
    "TailsitError", "VehicleFileError", "InputError", "SolverError",
    "Vehicle", "TransitionNlp", "airfoil_coefficients", "linearize", "simulate",
    "stability_grid", "transition", "fly", "wind_limits", "study",
    "trim_envelope", "trim_grid", "trim_point", "trim_residual", "write_reference_vehicle",
    "START_FACTORS", "COARSE_NODES", "COARSE_ACTIVE_SET_TRIES", "RETIME_ROUNDS", "FINE_RETIME_ROUNDS",
    "FINE_QP_REFINEMENT_BELOW_KKT", "SINGLE_QP_ACTIVE_SET_BELOW_KKT", "ipopt_problem",
]
