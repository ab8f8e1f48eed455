"""`SimulationConfig`: solver choice, tolerances, output grid (static Python scalars)."""

from __future__ import annotations

import math

import diffrax
import equinox as eqx

__all__ = ["SimulationConfig", "SOLVERS", "ADJOINTS", "FORMULATIONS", "step_budget"]


def step_budget(duration: float, steps_per_second: float = 4000.0, constant_step=None) -> int:
    """Solver step budget (`max_steps`, static) for a run of `duration` [s]: a power of two
    of `steps_per_second · duration + 2000` (adaptive steps) or of `duration /
    constant_step + 10` (a constant step [s]), so that nearby speeds and lengths share one
    compiled function; the loop stops at the end of the run, not at the budget, and a run
    that exhausts it is reported as failed, never silently truncated."""
    if constant_step is not None:
        needed = math.ceil(duration / constant_step) + 10
    else:
        needed = steps_per_second * duration + 2000
    return 1 << int(math.ceil(math.log2(needed)))


FORMULATIONS = ("reference", "condensed")
SOLVERS = ("tsit5", "dopri5", "dopri8", "bosh3", "kvaerno5", "kvaerno3")
ADJOINTS = ("recursive", "forward", "direct")


class SimulationConfig(eqx.Module):
    """How `simulate` integrates and samples a run (all fields static).

    **Fields**
    - `solver`: `"tsit5"` (default, explicit adaptive Runge–Kutta 5(4)), `"dopri5"`,
      `"dopri8"`, `"bosh3"` (Bogacki–Shampine 3(2): 3 evaluations per step against 6, the
      larger stability interval per evaluation; at rtol 1e-5 ≈ 1.3× faster than Tsit5 on
      the stability-limited reference formulation, but not accurate where a wheel lifts
      and lands: docs/performance.md §9), or the implicit
      (L-stable ESDIRK) `"kvaerno5"`, `"kvaerno3"`; or any
      diffrax ODE solver object (`diffrax.Tsit5()`, `diffrax.Kvaerno5(root_finder=…)`:
      what `cwjax.RunSpec.paper(solver=…)` passes on). It must be hashable (it is part of
      the compiled function's key).
    - `rtol`, `atol`: adaptive step-size tolerances (PID controller). The stiff wheel–rail
      contact limits explicit solvers by stability, not accuracy, so tighter tolerances cost
      little extra.
    - `pcoeff`, `icoeff`: PID step-size controller coefficients (diffrax `PIDController`;
      defaults 0.3, 0.4: fewer rejected steps on this stability-limited problem).
    - `constant_step` [s] or `None`: if set, a fixed step (no error control) — useful for
      gradient checks against finite differences (no discrete step-size decisions).
    - `dt0` [s]: first trial step.
    - `output_spacing` [m]: distance between output samples (0.5 m, EN 14363 processing).
    - `start`, `end` [m] or `None`: track positions of the car-body centre at the start and
      end of the run. Default: the vehicle just fully on the track (`a + l` from each end).
    - `load_ramp` [m]: distance from `start` over which the aerodynamic loads are faded in
      (C¹ smoothstep); the initial state is the equilibrium without them. 0 = no ramp (the
      equilibrium then includes the loads at t = 0).
    - `max_steps` or `None`: solver step budget; default sized from the run duration,
      `steps_per_second · duration + 2000`.
    - `steps_per_second`: sizing rate for the default budget (default 4000 s⁻¹, ≈ 4× the
      stability-limited rate of Tsit5 on this model).
    - `min_speed` [m/s]: speed assumed for sizing when the speed is traced (inside a user's
      `vmap`/`jit`), default 10 m/s.
    - `adjoint`: `"recursive"` (diffrax `RecursiveCheckpointAdjoint`, reverse mode),
      `"forward"` (diffrax `ForwardMode`, for `jax.jacfwd`), `"direct"`.
    - `checkpoints`: number of checkpoints of the recursive adjoint (`None`: diffrax's
      default from `max_steps`).
    - `equilibrium_iterations`: Newton steps of the initial equilibrium.
    - `formulation`: `"reference"` (default: every wheelset coordinate dynamic on the Hertz
      contact, `cwjax.vehicle.evaluate`) or `"condensed"` (wheelset vertical and roll
      quasi-static, following the rails through the contact with unilateral release:
      `cwjax.vehicle.condensed_evaluate`, docs/notes/formulations.md): the same physics
      without the 160–196 Hz contact modes that limit explicit steps.
    """

    solver: str | diffrax.AbstractSolver = eqx.field(static=True, default="tsit5")
    rtol: float = eqx.field(static=True, default=1e-6)
    atol: float = eqx.field(static=True, default=1e-8)
    pcoeff: float = eqx.field(static=True, default=0.3)
    icoeff: float = eqx.field(static=True, default=0.4)
    constant_step: float | None = eqx.field(static=True, default=None)
    dt0: float = eqx.field(static=True, default=1e-4)
    output_spacing: float = eqx.field(static=True, default=0.5)
    start: float | None = eqx.field(static=True, default=None)
    end: float | None = eqx.field(static=True, default=None)
    load_ramp: float = eqx.field(static=True, default=20.0)
    max_steps: int | None = eqx.field(static=True, default=None)
    steps_per_second: float = eqx.field(static=True, default=4000.0)
    min_speed: float = eqx.field(static=True, default=10.0)
    adjoint: str = eqx.field(static=True, default="recursive")
    checkpoints: int | None = eqx.field(static=True, default=None)
    equilibrium_iterations: int = eqx.field(static=True, default=25)
    formulation: str = eqx.field(static=True, default="reference")

    def __check_init__(self):
        if isinstance(self.solver, diffrax.AbstractSolver):
            try:
                hash(self.solver)
            except TypeError as err:
                raise ValueError(
                    f"solver = {type(self.solver).__name__}(…) is not hashable; allowed: a "
                    "hashable diffrax solver (its settings are part of the compiled key)"
                ) from err
        elif self.solver not in SOLVERS:
            raise ValueError(
                f"solver = {self.solver!r}; allowed: {SOLVERS} or a diffrax solver object"
            )
        if self.formulation not in FORMULATIONS:
            raise ValueError(f"formulation = {self.formulation!r}; allowed: {FORMULATIONS}")
        if self.adjoint not in ADJOINTS:
            raise ValueError(f"adjoint = {self.adjoint!r}; allowed: {ADJOINTS}")
        for name in ("rtol", "atol", "dt0", "output_spacing", "steps_per_second", "min_speed"):
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"{name} = {value!r} must be > 0")
        if self.constant_step is not None and not self.constant_step > 0:
            raise ValueError(f"constant_step = {self.constant_step!r} [s] must be > 0 or None")
        if self.load_ramp < 0:
            raise ValueError(f"load_ramp = {self.load_ramp!r} m must be ≥ 0")
        if self.max_steps is not None and self.max_steps < 1:
            raise ValueError(f"max_steps = {self.max_steps!r} must be ≥ 1 or None")
        if self.equilibrium_iterations < 1:
            raise ValueError(f"equilibrium_iterations = {self.equilibrium_iterations!r} ≥ 1")
