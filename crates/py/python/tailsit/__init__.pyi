from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]

class TailsitError(Exception): ...
class VehicleFileError(TailsitError): ...
class InputError(TailsitError): ...
class SolverError(TailsitError): ...

class Vehicle:
    """A tail-sitter vehicle (vehicle file + high-lift configuration)."""
    @staticmethod
    def reference(hld: str = "none") -> "Vehicle":
        """The reference vehicle with hld in {"none", "flaps", "slats", "flaps+slats"}."""
    @staticmethod
    def load(path: Union[str, PathLike], hld: Optional[str] = None) -> "Vehicle":
        """Loads a vehicle TOML file; raises VehicleFileError naming file, field and value."""
    def with_hld(self, hld: str) -> "Vehicle": ...
    def with_propeller_model(self, model: str) -> "Vehicle":
        """model: "metamodel" (RBF, default), "bemt" (direct blade element/momentum),
        "table" (the network tabulated) or "bemt_table" (the BEMT tabulated)."""
    def with_models(self, models: str) -> "Vehicle":
        """The same vehicle with a model set: "paper" or "validated"."""
    @property
    def models(self) -> Optional[str]:
        """The model set of the vehicle's description ("paper", "validated"), None when neither."""
    @property
    def hld(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def mass_kg(self) -> float: ...
    @property
    def source(self) -> str: ...
    def resolved_toml(self) -> str:
        """The description as TOML with its table paths resolved."""
    def spec_toml(self) -> str:
        """Every parameter as TOML text (units in the names)."""
    def with_spec_toml(self, toml: str) -> "Vehicle":
        """A copy with changed parameters (validated)."""
    def forces(self, states: Array, controls: Array) -> Dict[str, Array]:
        """Forces (N), moments (N m) and diagnostics for states (n, 7) [U, W m/s, theta rad,
        Q rad/s, X, H m, omega rad/s] and controls (n, 2) [elevator rad, throttle V]."""
    def derivative(self, states: Array, controls: Array) -> Array:
        """State derivatives (n, 7), equations (1)-(7)."""
    def jacobian(self, states: Array, controls: Array) -> Tuple[Array, Array]:
        """Exact Jacobians (A (n, 7, 7) = d xdot/dx, B (n, 7, 2) = d xdot/du), no finite differences."""
    def summary(self) -> Dict[str, object]:
        """Design summary (the fields of `tailsit design --json`; NaN as None)."""
    def propeller(self, omega_rad_s: Array, u_p_m_s: Array, w_p_m_s: Array, model: str = "metamodel") -> Dict[str, Array]:
        """thrust_n, torque_nm, inplane_force_n, induced_velocity_m_s of one propeller, and
        in_model_range (bool): inside the metamodel's training box, where its outputs are
        not clamped to the box's faces (direct BEMT: omega > 0)."""
    def motor(self, voltage_v: Array, omega_rad_s: Array) -> Dict[str, Array]:
        """torque_nm, current_a, power_w of one motor, equation (8)."""

class TransitionNlp:
    """The NLP of a transition: min f(x) s.t. c(x) = 0, g(x) >= 0, lo <= x <= hi."""
    def __init__(self, vehicle: Vehicle, direction: str = "outbound", weights: Union[str, Sequence[float], None] = None, speed_m_s: float = 16.0, nodes: int = 80, t_f_guess_s: float = 5.0) -> None: ...
    @property
    def n(self) -> int: ...
    @property
    def m_eq(self) -> int: ...
    @property
    def m_ineq(self) -> int: ...
    def initial_guess(self) -> Array: ...
    def bounds(self) -> Tuple[Array, Array]: ...
    def objective(self, x: Array) -> float: ...
    def gradient(self, x: Array) -> Array: ...
    def constraints(self, x: Array) -> Tuple[Array, Array]: ...
    def jacobian_structure(self) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]: ...
    def jacobian_values(self, x: Array) -> Array:
        """Exact Jacobian values (dual numbers through the RK4 sub-steps)."""
    def hessian_structure(self) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
        """Lower-triangle sparsity of the Lagrangian's Hessian (IPOPT's hessianstructure)."""
    def hessian_values(self, x: Array, lagrange: Array, obj_factor: float) -> Array:
        """Exact Hessian of obj_factor f + sum lagrange_i g_i (IPOPT's hessian)."""
    def t_f(self, x: Array) -> float:
        """Final time, s."""
    def trajectory(self, x: Array) -> Dict[str, Array]:
        """The trajectory of a solution vector (e.g. another solver's), SI: time_s, the
        states and the controls over the nodes."""

def write_reference_vehicle(dir: Union[str, PathLike]) -> List[str]:
    """Writes the reference vehicle and its tables into dir as editable files."""
def airfoil_coefficients(path: Union[str, PathLike], alpha_deg: Array) -> Dict[str, Array]:
    """cl, cd, cm of a table file at angles of attack in degrees."""
def trim_point(vehicle: Vehicle, airspeed_m_s: float, gamma_deg: float = 0.0) -> Dict[str, object]:
    """One trim (airspeed m/s, flight-path angle deg): the fields of one trim_grid row."""
def trim_grid(vehicle: Vehicle, v_range: Tuple[float, float] = (0.0, 20.0), v_step: float = 0.25, gamma_range: Tuple[float, float] = (-90.0, 90.0), gamma_step: float = 1.0, threads: int = 0) -> Dict[str, Union[Array, List[str]]]:
    """The trim envelope grid: one equal-length array per CSV column (units in the names).
    Ctrl-C raises KeyboardInterrupt before the next airspeed row."""
def trim_residual(vehicle: Vehicle, airspeed_m_s: float, gamma_deg: float, z: Array) -> Array:
    """Scaled trim residual (4,) at unknowns z = (alpha rad, omega rad/s, elevator rad, throttle V)."""
def trim_envelope(vehicle: Vehicle, v_range: Tuple[float, float] = (0.0, 20.0), v_step: float = 0.25, gamma_range: Tuple[float, float] = (-90.0, 90.0), gamma_step: float = 1.0) -> Dict[str, object]:
    """Per airspeed: gamma_min_deg, gamma_max_deg, max_descent_rate_m_s, level_feasible; and line_* segments."""
START_FACTORS: List[float]
"""Final-time factors (times t_f_guess_s) of a transition solve's starts."""
COARSE_NODES: int
"""Intervals the starts are solved on when a solve has more (the best is then refined on the solve's mesh beside the first start)."""
COARSE_ACTIVE_SET_TRIES: int
"""Active-set tries of the second copy of each start in a multi-start solve (0: no copy; see active_set_tries)."""
RETIME_ROUNDS: int
"""Default rounds of a multi-start solve's re-timed local search on its coarse mesh (0: none; see retime_rounds)."""
FINE_RETIME_ROUNDS: int
"""Rounds of the re-timed local search on a finer solve's own mesh (at most retime_rounds; the one-interval moves)."""
FINE_QP_REFINEMENT_BELOW_KKT: Optional[float]
"""KKT measure at or below which a multi-start's solves on its fine mesh, and a single solve, refine Clarabel's KKT solves (None: always; see qp_refinement_below_kkt)."""
SINGLE_QP_ACTIVE_SET_BELOW_KKT: Optional[float]
"""KKT measure at or below which a single solve's QPs are first tried on the last QP's active set (None: never; see qp_active_set_below_kkt)."""
def transition(vehicle: Vehicle, direction: str = "outbound", weights: Union[str, Sequence[float], None] = None, speed_m_s: float = 16.0, nodes: int = 80, t_f_guess_s: float = 5.0, start_factors: Optional[Sequence[float]] = None, hessian: str = "mirror", restoration_iterations: int = 0, stall_iterations: int = 20, active_set_tries: int = 0, retime_rounds: Optional[int] = None, qp_refinement_below_kkt: Optional[float] = None, qp_active_set_below_kkt: Optional[float] = None) -> Dict[str, object]:
    """Optimal transition by the built-in SQP, the best of the starts at t_f_guess_s
    times start_factors (default START_FACTORS; [1.0] for one start): status (and status_detail naming, e.g., the non-finite
    constraint), iterations, t_f_s, timings, qp_solves and qp_active_set_solves (QPs solved,
    and of them on a predicted active set), time histories, starts (each solve's name,
    status, objective, t_f_s, iterations: the coarse starts, then their re-timed solves, then the refined best and the first start on the solve's mesh, then the re-timed best's refinement where the search lowered the coarse best). hessian: how the SQP makes the Hessian's
    negative curvature positive ("mirror", the default; "adaptive": faster on the paper's
    cases, possibly another local optimum; "clip"; "shared"). restoration_iterations: the
    SQP's feasibility-restoration phase after a failed line search, at most this many
    iterations (0, the default: none). stall_iterations: consecutive elastic SQP
    iterations after which a solve whose violation has not fallen by 10 % over them ends
    as "stalled" (0: never). active_set_tries: each QP of every solve first solved on the
    previous QP's active set, corrected at most this many times (0, the default: none,
    but each start of a multi-start is also solved with COARSE_ACTIVE_SET_TRIES; with
    k > 0 the starts are solved once, all with k: faster, but other optima).
    retime_rounds (default RETIME_ROUNDS): rounds of the multi-start's re-timed local
    search on its coarse mesh (the best coarse optimum re-timed, start trim prepended,
    final trim appended, first or last 1 or 2 intervals dropped, and solved again while
    that lowers it; its best refined beside the other solves; then one round of the
    one-interval moves from the best solve on the solve's own mesh; 0: none).
    qp_refinement_below_kkt: Clarabel's iterative refinement only in the QPs of iterates
    whose KKT measure is at or below this (None, the default: FINE_QP_REFINEMENT_BELOW_KKT
    on a multi-start's fine mesh and in a single solve, every QP in the coarse starts;
    float("inf"): in every QP). qp_active_set_below_kkt: the QPs of iterates whose KKT
    measure is at or below this first tried on the last QP's active set
    (active_set_tries corrections, or 6), in every solve (None, the default:
    SINGLE_QP_ACTIVE_SET_BELOW_KKT, 1e-1, in a single solve where active_set_tries is
    0, never in a multi-start; 0.0: never; the five paper cases from one start at the
    same optima in 0.84 x the instructions). Ctrl-C raises KeyboardInterrupt
    at the next SQP iteration."""
def ipopt_problem(nlp: TransitionNlp, on_iteration: Optional[Callable[[], None]] = None) -> Any:
    """A cyipopt.Problem of `nlp` (needs cyipopt): exact gradient, sparse Jacobian and
    exact Hessian of the Lagrangian; equalities and inequalities as constraint bounds,
    infinite variable bounds as +-1e20. Options are the caller's (add_option)."""
def linearize(vehicle: Vehicle, airspeed_m_s: float, gamma_deg: float = 0.0, reduced: bool = False) -> Dict[str, object]:
    """Linear model at a trim: a (n, n), b (n, 2), states, inputs, eigenvalues (complex),
    modes, controllability, trim_state, trim_control, lqr_k; X left out; reduced=True
    eliminates the motor state."""
def stability_grid(vehicle: Vehicle, v_range: Tuple[float, float] = (0.0, 20.0), v_step: float = 0.25, gamma_range: Tuple[float, float] = (-90.0, 90.0), gamma_step: float = 1.0, threads: int = 0) -> Dict[str, Union[Array, List[str]]]:
    """Least stable mode per trim-grid point (columns of `tailsit stability --csv`)."""
def fly(vehicle: Vehicle, direction: str = "outbound", controller: str = "lqr", feedforward: str = "trim", speed_m_s: float = 16.0, headwind_m_s: float = 0.0, up_m_s: float = 0.0, turbulence: Optional[str] = None, seed: int = 1, gust_up_m_s: float = 0.0, gust_start_s: float = 2.0, duration_s: Optional[float] = None, runs: Optional[int] = None) -> Dict[str, object]:
    """Closed-loop flight in wind (arrays, success, failures, measures), or with runs=N
    a Monte Carlo summary. Ctrl-C raises KeyboardInterrupt."""
def wind_limits(vehicle: Vehicle, descent_rates_m_s: List[float] = [0.0, 1.0, 2.0], max_wind_m_s: float = 20.0, step_m_s: float = 0.5) -> List[Dict[str, object]]:
    """Largest steady headwind for hover and vertical descent over a point."""
def simulate(vehicle: Vehicle, state: Array, times_s: Array, controls: Array, duration_s: float = 10.0, step_s: float = 0.001, log_every: int = 10, csv: Optional[Union[str, PathLike]] = None, mcap: Optional[Union[str, PathLike]] = None) -> Dict[str, Array]:
    """RK4 simulation with a control schedule; writes CSV and MCAP like the CLI.
    Ctrl-C raises KeyboardInterrupt within 1000 steps."""
