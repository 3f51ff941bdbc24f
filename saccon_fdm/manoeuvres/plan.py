"""Plan a manoeuvre: build the problem, solve it with the LGL transcription, keep the record.

Python API::

    from saccon_fdm.manoeuvres import plan, write_outputs, check_plan
    from saccon_fdm.manoeuvres.plots import draw_plan
    result = plan("pull-up")              # or a ManoeuvreSpec (edited with spec.with_changes)
    result.summary()                      # status, final_time_s, solve_time_s, nodes, ...
    write_outputs(result, "out/pull-up", draw=draw_plan)  # CSV, JSON, PNG, JSBSim root with the run script
    check_plan(result).passed

``PlanSettings.refine`` (default on) refines the grid until the discretisation error between
the nodes (:mod:`saccon_fdm.manoeuvres.accuracy`: the planner's own equations of motion
integrated under the planned controls, against the plan) is below ``refine_target`` times the
JSBSim check's segment tolerances in every segment: a segment above it is split into
``ceil(sqrt(e / target))`` (2 to 4) equal segments with the spec's node count, and the problem is
re-solved from the interpolated solution.  Without it a plan can be optimal at its nodes and still
fail the check between them (the lazy eights on 4 x 8 nodes: 0.75 deg and 1.7 deg/s between the
nodes in our own EOM, as in JSBSim).

``PlanSettings.polish`` (off by default; CLI ``--polish``) re-solves on the exact (linear,
JSBSim-identical) interpolants from the smooth B-spline solution on its refined grid: one IPOPT
run warm-started with the B-spline multipliers and capped at ``polish_max_iter`` (150)
iterations, then, if that does not reach 'optimal' or 'feasible' and ``polish_restart`` is on,
one cold start from the same point with ``max_iter`` (1500) iterations.  It is off because it
cannot converge on the library's manoeuvres: the linear tables are only C0 (their gradient
jumps at every breakpoint, 1 deg apart in alpha, beta and delta_ail), and the optimum of a
manoeuvre sits on such kinks (turn-90: beta on its -5 and +8 deg bounds, which are
breakpoints, at 9 of 32 nodes; delta_ail within 1e-3 deg of a breakpoint at an interior node).
There no point satisfies IPOPT's smooth optimality conditions and the iterates cycle
(measured: a period-3 cycle of the dual infeasibility 1.5e-3 -> 13 -> 150 with the objective
fixed to 6 digits, 0.16 % below the B-spline plan's, with or without IPOPT's bound relaxation)
until the iteration limit (docs/optimal.md).  The B-spline plan is flown; the JSBSim check measures the table
difference within its tolerances.  Trim, which has no active bound, polishes in 3 iterations.

Refined passes start from the best solution so far, interpolated; a failed pass is retried
once with IPOPT's monotone barrier, and if that fails too the previous solution is kept, never
lost.

References
----------
.. [1] Patterson, M. A., Hager, W. W. and Rao, A. V., "A ph mesh refinement method for optimal
   control", Optimal Control Applications and Methods 36(4), 2015 (error estimate; here with an
   h-only split rule).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field

import numpy as np

from cfd.fields import check_fields, setting
from saccon_fdm.manoeuvres.accuracy import SEGMENT_TOLERANCES, discretisation_errors, normalised_errors
from saccon_fdm.manoeuvres.library import get_spec
from saccon_fdm.manoeuvres.problem import ManoeuvreProblem, build_problem
from saccon_fdm.manoeuvres.spec import ManoeuvreSpec
from saccon_fdm.optimal import IpoptSettings, LGLGrid, LGLTranscription, Solution
from saccon_fdm.optimal.settings import check_flags
from saccon_fdm.tables.model import AeroTableModel

__all__ = ["PlanSettings", "ManoeuvrePlan", "plan"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlanSettings:
    """Settings of the planner.

    Attributes
    ----------
    aero_method : {"bspline", "linear"}
        Interpolant of the first solve.
    polish : bool
        Re-solve on the linear interpolants from the first solution (off: it does not converge on
        the tables' kinks; see the module docstring).
    max_iter : int
        IPOPT iteration limit of the first solve.
    polish_restart : bool
        After a warm polish that does not succeed, one cold start with ``max_iter`` iterations
        (see the module docstring).
    polish_max_iter : int
        IPOPT iteration limit of the polish (the kinked linear tables can make IPOPT wander).
    tol : float
        IPOPT tolerance.
    refine : bool
        Refine the grid until the discretisation error is within ``refine_target`` (module
        docstring).
    refine_target : float
        Largest discretisation error per segment as a fraction of the JSBSim check's segment
        tolerances [-] (the rest is left to the model difference and JSBSim's own integration).
    max_refinements : int
        Refinement passes per stage (B-spline solve, polish).
    max_segments : int
        No split beyond this many segments.
    """

    aero_method: str = setting("bspline", choices=("bspline", "linear"), doc="interpolant of the first solve")
    polish: bool = False
    max_iter: int = setting(1500, lo=1, integer=True, doc="IPOPT iteration limit of the first solve")
    polish_max_iter: int = setting(150, lo=1, integer=True, doc="IPOPT iteration limit of the polish")
    polish_restart: bool = True
    tol: float = setting(1e-7, lo=0.0, hi=1e-2, lo_open=True, hi_open=True, doc="IPOPT tolerance")
    refine: bool = True
    refine_target: float = setting(0.4, lo=0.0, hi=1.0, lo_open=True, doc="error target / check tolerance")
    max_refinements: int = setting(4, lo=0, integer=True, doc="refinement passes per stage")
    max_segments: int = setting(48, lo=1, integer=True, doc="no split beyond this many segments")

    def __post_init__(self) -> None:
        check_fields(self, "PlanSettings")
        check_flags(self, "PlanSettings")


@dataclass(frozen=True)
class ManoeuvrePlan:
    """A solved manoeuvre.

    Attributes
    ----------
    problem : ManoeuvreProblem
        The problem the kept solution belongs to (its aero method is the one flown).
    solution : Solution
        Planner 16-state (12 states + 4 effector positions) and effector rates at the LGL nodes.
    settings : PlanSettings
    solve_time_s : float
        Wall time of all solves (problem building excluded) [s].
    build_time_s : float
        Wall time of building the problem(s) (trim, CasADi graph) [s].
    history : list of dict
        One entry per solve: aero method, status, iterations, time, nodes, segments and the
        largest normalised discretisation error (error / check tolerance).
    discretisation_error : list of dict
        Per segment of the kept solution: the largest error between the nodes per check group
        (:func:`~saccon_fdm.manoeuvres.accuracy.discretisation_errors`).
    """

    problem: ManoeuvreProblem
    solution: Solution
    settings: PlanSettings
    solve_time_s: float
    build_time_s: float
    history: list = field(default_factory=list)
    discretisation_error: list = field(default_factory=list)

    @property
    def spec(self) -> ManoeuvreSpec:
        """The manoeuvre specification that was planned."""
        return self.problem.spec

    @property
    def status(self) -> str:
        """The solver status of the solution (e.g. ``optimal``)."""
        return self.solution.status

    def states(self, t=None) -> np.ndarray:
        """The 12 EOM states at the nodes (t None) or interpolated at times t [s], shape (m, 12)."""
        x = self.solution.states if t is None else self.solution.interpolate(t, "states")
        return x[:, :12]

    def controls(self, t=None) -> np.ndarray:
        """The 4 effector positions (eta_theta, delta_ail, eta_psi, eta_T), shape (m, 4)."""
        x = self.solution.states if t is None else self.solution.interpolate(t, "states")
        return x[:, 12:16]

    def summary(self) -> dict:
        """JSON-ready summary (status, final_time_s, solve_time_s, nodes, ...)."""
        s = self.solution.summary()
        s.update(name=self.spec.name, solve_time_s=self.solve_time_s, build_time_s=self.build_time_s,
                 aero_method=self.problem.aero_method, cg_x_model_m=self.problem.aircraft.cg_x_model,
                 objective_kind=self.spec.objective, solves=self.history,
                 trim={k: v for k, v in self.problem.trim.to_dict().items() if k not in ("state", "controls")})
        if self.discretisation_error:
            s["discretisation_error"] = {
                g: max(e[g] for e in self.discretisation_error) for g in self.discretisation_error[0]
            }
        x = self.solution.states
        s["ranges"] = {
            "altitude_gain_m": float(-(x[-1, 2] - x[0, 2])),
            "alpha_deg": [float(np.degrees(x[:, 4].min())), float(np.degrees(x[:, 4].max()))],
            "beta_deg": [float(np.degrees(x[:, 5].min())), float(np.degrees(x[:, 5].max()))],
            "V_mps": [float(x[:, 3].min()), float(x[:, 3].max())],
            "max_rate_deg_s": float(np.degrees(np.abs(x[:, 6:9]).max())),
            "psi_final_deg": float(np.degrees(x[-1, 11])),
        }
        return s


def _transcription(grid: LGLGrid, settings: PlanSettings, max_iter: int, warm: bool = False,
                   monotone: bool = False) -> LGLTranscription:
    """The transcription of one solve: ``warm`` reuses the guess's multipliers (same grid);
    ``monotone`` runs IPOPT's monotone barrier (the retry of a failed refined pass: another path
    from the same point, as :func:`~saccon_fdm.optimal.refinement.solve_with_refinement` does).
    """
    return LGLTranscription(grid.breakpoints, grid.nodes_per_segment,
                            IpoptSettings(max_iter=max_iter, tol=settings.tol, acceptable_tol=1e-5,
                                          warm_start_multipliers=warm,
                                          mu_strategy="monotone" if monotone else "adaptive"))


def split_grid(grid: LGLGrid, errors: np.ndarray, target: float, nodes: int, max_segments: int) -> LGLGrid:
    """h-refinement: each segment with normalised error e > target is split into
    min(4, max(2, ceil(sqrt(e / target)))) equal segments of ``nodes`` nodes.
    """
    breaks, counts = [0.0], []
    for k in range(grid.num_segments):
        b0, b1 = grid.breakpoints[k], grid.breakpoints[k + 1]
        e = float(errors[k])
        parts = 1 if not e > target else min(4, max(2, math.ceil(math.sqrt(e / target))))
        if grid.num_segments + len(counts) - k + parts - 1 > max_segments:
            parts = 1
        breaks.extend(np.linspace(b0, b1, parts + 1)[1:].tolist())
        counts.extend([grid.nodes_per_segment[k] if parts == 1 else nodes] * parts)
    breaks[-1] = 1.0
    return LGLGrid(tuple(breaks), tuple(counts))


def _solve_refined(problem: ManoeuvreProblem, settings: PlanSettings, grid: LGLGrid, guess, max_iter: int,
                   history: list, warm: bool = False):
    """Solve on ``grid`` and refine while a segment's error exceeds the target; (solution, errors).

    A refined pass starts from the best solution so far (interpolated); if it fails it is
    retried once with IPOPT's monotone barrier, and if that fails too the best solution is
    returned: a solution once found is never lost.
    """
    tol = dict(SEGMENT_TOLERANCES)

    def record(sol):
        errs = discretisation_errors(problem.phase, sol)
        norm = normalised_errors(errs, tol)
        history.append({"aero_method": problem.aero_method, "status": sol.status, "iterations": sol.iterations,
                        "solve_time_s": sol.solve_time_s, "objective": sol.objective, "tf_s": sol.tf,
                        "nodes": int(sol.grid.num_nodes), "segments": int(sol.grid.num_segments),
                        "max_normalised_error": float(norm.max())})
        return errs, norm

    sol = _transcription(grid, settings, max_iter, warm).solve(problem.phase, guess)
    errs, norm = record(sol)
    if not sol.success:
        return sol, errs
    for _ in range(settings.max_refinements):
        if not settings.refine or norm.max() <= settings.refine_target:
            break
        finer = split_grid(
            sol.grid, norm, settings.refine_target, problem.spec.nodes_per_segment, settings.max_segments
        )
        if finer == sol.grid:
            break
        log.info("plan %s: max error %.2f x tolerance on %d segments; refining to %d segments",
                 problem.spec.name, norm.max(), sol.grid.num_segments, finer.num_segments)
        new = _transcription(finer, settings, max_iter).solve(problem.phase, sol)
        new_errs, new_norm = record(new)
        if not new.success:
            new = _transcription(finer, settings, max_iter, monotone=True).solve(problem.phase, sol)
            new_errs, new_norm = record(new)
        if not new.success:
            log.warning("plan %s: the refined solve ended %s; keeping the %d-segment solution",
                        problem.spec.name, new.status, sol.grid.num_segments)
            break
        sol, errs, norm = new, new_errs, new_norm
    return sol, errs


def plan(
    spec: ManoeuvreSpec | str, tables: AeroTableModel | None = None, settings: PlanSettings = PlanSettings()
) -> ManoeuvrePlan:
    """Solve a manoeuvre of the library (by name) or any spec.

    Parameters
    ----------
    spec : ManoeuvreSpec or str
    tables : AeroTableModel, optional
        Default: the embedded low-fidelity SLE tables.
    settings : PlanSettings
    """
    if isinstance(spec, str):
        spec = get_spec(spec)
    if tables is None:
        from saccon_fdm.tables.io import load_tables

        tables = load_tables(None)
    t0 = time.perf_counter()
    problem = build_problem(spec, tables, settings.aero_method)
    build = time.perf_counter() - t0
    history: list = []
    grid = LGLGrid.create(spec.segments, spec.nodes_per_segment)
    sol, errs = _solve_refined(problem, settings, grid, problem.guess, settings.max_iter, history)
    if settings.polish and settings.aero_method != "linear" and sol.success:
        t1 = time.perf_counter()
        exact = build_problem(spec, tables, "linear", aircraft=problem.aircraft)
        build += time.perf_counter() - t1
        polished, perrs = _solve_refined(exact, settings, sol.grid, sol, settings.polish_max_iter, history, warm=True)
        if not polished.success and settings.polish_restart:
            # the warm start (B-spline multipliers) can leave IPOPT wandering on the kinks of the
            # linear tables; one cold start from the same primal point, with the full iteration limit
            log.info("plan %s: warm polish ended %s; retrying without the multipliers", spec.name, polished.status)
            polished, perrs = _solve_refined(exact, settings, sol.grid, sol, settings.max_iter, history, warm=False)
        if polished.success:
            problem, sol, errs = exact, polished, perrs
        else:
            log.warning(
                "plan %s: the polish on the linear tables ended %s; keeping the B-spline solution",
                spec.name,
                polished.status,
            )
    total = sum(h["solve_time_s"] for h in history)
    log.info(
        "plan %s: %s, tf %.3f s, %d nodes, %.2f s solving", spec.name, sol.status, sol.tf, sol.grid.num_nodes, total
    )
    return ManoeuvrePlan(problem, sol, settings, total, build, history, errs)
