"""Virtual machining of one peripheral pass: the time-domain simulation and its result.

:func:`simulate_pass` integrates the wall's modes (``simulation.wall``) under the
regenerative cutting force of every disc of every flute (``simulation.cutter``,
``simulation.kernel``), with the support head's unilateral contact
(``simulation.contact``) and, if given, a support-force controller in the loop.
The tool advances along Xw at the feed speed c N n / 60 from ``x_start_mm`` to
``x_stop_mm``; the cut covers Yw = 0 .. -a (tool tip at the bottom of the cut,
as the SLE models assume, ``sle_models._common``).

The pass is cut into segments (every ``segment_mm`` of travel, and at every
control period): within a segment the mode shapes at the discs and at the head,
the head's push and the exact transition matrices are constant. With modes
given at one point (uniform shapes) and a head that does not move, one
segment covers the pass between control periods.

Output (:class:`PassResult`): the machined surface as the SLE over (x, height),
the force and support-force histories, the wall's motion at the cut and at the
head, where the head lost contact, the chatter verdict (``simulation.chatter``)
and, if the state blew up, where (``diverged``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from simulation.chatter import ChatterVerdict, detect_chatter
from simulation.contact import SupportHead
from simulation.cutter import cutter_tables
from simulation.kernel import ENGINES, numba_available, run_segment_numba, run_segment_numpy
from simulation.wall import ModalWall, check_time_step, zoh_matrices
from thinwall_base.errors import InvalidParameterError

__all__ = ["simulate_pass", "PassResult", "minimum_steps_per_tooth", "DEFAULT_MAX_STEPS", "DIVERGENCE_FACTOR", "estimated_seconds",
           "SECONDS_PER_ELEMENT_STEP", "SECONDS_PER_STEP"]

#: Most time steps one pass simulates unless told otherwise (about 12 bytes x 8 histories each). [-]
DEFAULT_MAX_STEPS = 5_000_000
#: A wall displacement larger than this many times (radial depth + feed) is a numerical blow-up,
#: not chatter: the tool would have left the cut long before (chatter saturates once flutes leave). [-]
DIVERGENCE_FACTOR = 100.0
#: Measured cost of the numba kernel (benchmarks/simulation_pass.py, one core): per step and per
#: flute-disc element, and per step. [s]
SECONDS_PER_ELEMENT_STEP = 3.5e-8
SECONDS_PER_STEP = 1e-6


def estimated_seconds(n_steps: int, n_elements: int, engine: str = "numba") -> float:
    """Rough run time of ``n_steps`` steps over ``n_elements`` flute-discs (measured constants). [s]"""
    per_step = SECONDS_PER_STEP + SECONDS_PER_ELEMENT_STEP * n_elements
    return float(n_steps * per_step * (1.0 if engine == "numba" else 40.0))


@dataclass
class PassResult:
    """What a simulated pass leaves and does.

    Histories (one value per time step, T): ``time_s``, ``x_mm`` (tool position along Xw),
    ``force_y_N`` (normal force on the tool, = the cutting force pushing the wall away),
    ``force_x_N``, ``support_force_N``, ``wall_at_cut_mm`` (w at the reference disc, away
    from the tool), ``wall_at_head_mm``, ``in_contact``, ``push_mm`` (the head's push),
    ``left_cut_fraction`` (share of the engaged flute-discs whose chip would be negative).

    Surface: ``surface_x_mm`` (X,), ``surface_y_mm`` (D,) Yw of each disc, ``surface_sle_mm``
    (X, D): per revolution the deepest flute's surface (the SLE, > 0 material left),
    averaged over each ``x_step_mm`` bin. ``events`` holds every generation event per disc
    (time, SLE, flute) for finer checks.
    """

    time_s: np.ndarray
    x_mm: np.ndarray
    force_y_N: np.ndarray
    force_x_N: np.ndarray
    support_force_N: np.ndarray
    wall_at_cut_mm: np.ndarray
    wall_at_head_mm: np.ndarray
    in_contact: np.ndarray
    push_mm: np.ndarray
    left_cut_fraction: np.ndarray
    surface_x_mm: np.ndarray
    surface_y_mm: np.ndarray
    surface_sle_mm: np.ndarray
    events: dict
    chatter: ChatterVerdict
    diverged: bool
    diverged_at: dict | None
    contact_lost_mm: list
    supported: bool
    steps_per_tooth: int
    dt_s: float
    tooth_period_s: float
    n_discs: int
    engine: str
    reference_y_mm: float
    warnings: list = field(default_factory=list)
    inputs: dict = field(default_factory=dict)

    @property
    def max_sle_mm(self) -> float:
        finite = self.surface_sle_mm[np.isfinite(self.surface_sle_mm)]
        return float(np.max(np.abs(finite))) if finite.size else float("nan")

    def sle_along(self, y_mm: float) -> tuple[np.ndarray, np.ndarray]:
        """The machined surface along the line Yw = y_mm (nearest disc): (x [mm], SLE [mm])."""
        d = int(np.argmin(np.abs(self.surface_y_mm - y_mm)))
        return self.surface_x_mm, self.surface_sle_mm[:, d]

    def settled_sle(self, y_mm: float, *, revolutions: int = 20) -> float:
        """The SLE a probe reads on the line Yw = y_mm (nearest disc) once the cut has settled. [mm]

        Per revolution the deepest flute's surface (as :attr:`surface_sle_mm`); a stable cut: the last
        revolution's; a chattering one: the mean of the last ``revolutions`` (the surface then changes
        from tooth to tooth, and a probe sees its average). NaN before one revolution.
        """
        d = int(np.argmin(np.abs(self.surface_y_mm - y_mm)))
        flutes = int(self.inputs.get("flutes", 1))
        m = int(self.events["count"][d]) // flutes * flutes
        if m == 0:
            return float("nan")
        per_rev = self.events["sle_mm"][d, :m].reshape(-1, flutes).min(axis=1)
        return float(np.mean(per_rev[-revolutions:]) if self.chatter.chatter else per_rev[-1])

    def summary(self) -> dict:
        return {"chatter": bool(self.chatter.chatter),
                "chatter_frequency_Hz": self.chatter.frequency_Hz if self.chatter.chatter else None,
                "max_sle_mm": self.max_sle_mm, "contact_lost_mm": self.contact_lost_mm,
                "diverged": self.diverged, "diverged_at": self.diverged_at,
                "growth_per_tooth": self.chatter.growth_per_tooth,
                "non_synchronous_ratio": self.chatter.non_synchronous_ratio,
                "max_support_force_N": float(np.max(self.support_force_N)) if self.supported else None,
                "min_support_force_N": float(np.min(self.support_force_N)) if self.supported else None,
                "max_force_y_N": float(np.max(self.force_y_N)), "steps_per_tooth": self.steps_per_tooth,
                "time_step_s": self.dt_s, "n_discs": self.n_discs, "engine": self.engine}


def _coupled_matrices(wall: ModalWall, shape_s, k_s: float, c_s: float, dt: float):
    n = wall.n_modes
    om = wall.omega_rad_per_s
    K = np.diag(om**2) + k_s * np.outer(shape_s, shape_s)
    C = np.diag(2.0 * wall.damping_ratio * om) + c_s * np.outer(shape_s, shape_s)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
    B = np.vstack([np.zeros((n, n)), np.eye(n)])
    phi, gam = zoh_matrices(A, B, dt)
    return A, phi, gam


def minimum_steps_per_tooth(wall: ModalWall, tooth_period_s: float, *, head: SupportHead | None = None,
                            x_mm: float = 0.0, y_mm: float = 0.0, least: int = 64) -> int:
    """Fewest steps per tooth period that :func:`simulate_pass` accepts (``least`` at the fewest).

    20 steps per period of the highest mode (:data:`simulation.wall.MIN_STEPS_PER_MODE_PERIOD`): the free
    wall's and, with ``head``, the supported system's with the head at (``x_mm``, ``y_mm``) (a stiff
    contact raises the highest frequency); ``x_mm`` may list positions along the pass (the largest need
    is taken: the coupled frequency follows the mode shapes at the head).
    """
    from simulation.wall import MIN_STEPS_PER_MODE_PERIOD

    top = float(np.max(wall.natural_frequency_Hz))
    if head is not None:
        y = y_mm if head.height_mm is None else float(head.height_mm)
        xs = np.atleast_1d(np.asarray(x_mm if head.fixed_x_mm is None else head.fixed_x_mm, dtype=float))
        for x in (xs[:1] if wall.uniform else xs):
            shape = np.asarray(wall.head_shape_at(float(x), y), dtype=float)
            A, _, _ = _coupled_matrices(wall, shape, head.stiffness_N_per_mm, head.damping_Ns_per_mm, tooth_period_s)
            top = max(top, float(np.max(np.abs(np.linalg.eigvals(A)))) / (2 * math.pi))
    return max(int(least), int(math.ceil(MIN_STEPS_PER_MODE_PERIOD * top * tooth_period_s * 1.01)))


def _contact_intervals(x_mm: np.ndarray, lost: np.ndarray) -> list:
    """[[x_from, x_to], ...] stretches of the pass where the head had lost contact. [mm]"""
    if not np.any(lost):
        return []
    edges = np.diff(np.concatenate([[0], lost.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [[float(x_mm[a]), float(x_mm[b])] for a, b in zip(starts, stops)]


def simulate_pass(scenario, wall: ModalWall, *, rpm: float | None = None, axial_depth_mm: float | None = None,
                  radial_depth_mm: float | None = None, x_start_mm: float = 0.0, x_stop_mm: float = -250.0,
                  head: SupportHead | None = None, controller=None, steps_per_tooth: int = 100,
                  disc_height_mm: float = 0.1, segment_mm: float = 1.0, x_step_mm: float = 1.0,
                  reference_y_mm: float | None = None, max_steps: int = DEFAULT_MAX_STEPS,
                  engine: str = "numba", progress=None, initial_state=None) -> PassResult:
    """Simulate one peripheral down-milling pass along Xw (module docstring).

    Parameters
    ----------
    scenario : forcecoef.scenario.Scenario
        Tool, cut (feed, milling; its rpm and depths unless overridden) and coefficients. [-]
    wall : ModalWall
        The wall's modes. [-]
    rpm, axial_depth_mm, radial_depth_mm : float or None
        Spindle speed and depths of cut (None: the scenario's). [rpm], [mm], [mm]
    x_start_mm, x_stop_mm : float
        The pass along Xw (either direction). [mm]
    head : SupportHead or None
        The support head (None: unsupported). [-]
    controller : SupportController or None
        A support-force controller in the loop (needs ``head``). [-]
    steps_per_tooth : int
        Time steps per tooth period (the regenerative delay falls on the grid). [-]
    disc_height_mm : float
        Axial disc height of the force model. [mm]
    segment_mm : float
        Travel between updates of the mode shapes at the moving cut and head. [mm]
    x_step_mm : float
        Bin width of the machined-surface output along X. [mm]
    reference_y_mm : float or None
        Yw of the disc whose motion the chatter detection and histories use (default the middle of the cut). [mm]
    max_steps : int
        Refuse passes with more time steps (the message says how long it would take). [-]
    engine : {"numba", "numpy"}
        Compiled kernel or the NumPy step loop (same algorithm). [-]
    progress : callable or None
        Called as ``progress(done_fraction)`` after each segment. [-]
    initial_state : array_like (2 n_modes,) or None
        Modal displacements and velocities at t = 0, from rest and a fresh surface (default: the
        nominal cut's periodic steady state and its surface, plus a small seed: :func:`_periodic_start`);
        w = phi . q. [mm^0.5 N^0.5 s], [mm^0.5 N^0.5]
    """
    if engine not in ENGINES:
        raise InvalidParameterError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    if engine == "numba" and not numba_available():
        engine = "numpy"
    cut, tool = scenario.cut, scenario.tool
    rpm = float(cut.rpm if rpm is None else rpm)
    depth = float(cut.axial_depth_mm if axial_depth_mm is None else axial_depth_mm)
    radial = float(cut.radial_depth_mm if radial_depth_mm is None else radial_depth_mm)
    if not (math.isfinite(rpm) and rpm > 0):
        raise InvalidParameterError(f"--rpm must be > 0, got {rpm!r}")
    if isinstance(steps_per_tooth, bool) or not isinstance(steps_per_tooth, (int, np.integer)) or steps_per_tooth < 8:
        raise InvalidParameterError(f"--steps-per-tooth must be an integer >= 8, got {steps_per_tooth!r}")
    if controller is not None and head is None:
        raise InvalidParameterError("--controller needs a support head (--support-force/--support-stiffness)")
    if tool.pitch_deg is not None and np.ptp(tool.pitch_deg) > 1e-9:
        raise InvalidParameterError("simulation: uneven pitch is not supported yet (the surface memory needs "
                                    "every flute on the angle grid)")
    tables = cutter_tables(scenario, axial_depth_mm=depth, radial_depth_mm=radial, disc_height_mm=disc_height_mm)
    S = int(steps_per_tooth)
    N = tool.flutes
    tooth_period = 60.0 / (N * rpm)
    dt = tooth_period / S
    omega = 2.0 * math.pi * rpm / 60.0
    nb = N * S
    speed = cut.feed_mm_per_tooth * N * rpm / 60.0   # table feed [mm/s]
    length = abs(x_stop_mm - x_start_mm)
    direction = -1.0 if x_stop_mm < x_start_mm else 1.0
    n_steps = int(math.ceil(length / speed / dt)) if length > 0 else 0
    if n_steps < 4 * S:
        raise InvalidParameterError(f"--x {x_start_mm:g}:{x_stop_mm:g}: the pass is {length:g} mm, shorter than "
                                    f"four tooth periods ({4 * cut.feed_mm_per_tooth:g} mm at the feed)")
    n_elements = N * tables.n_discs
    if n_steps > max_steps:
        raise InvalidParameterError(
            f"the pass needs {n_steps:,} time steps ({length:g} mm at {speed:.4g} mm/s = {length / speed:.3g} s of "
            f"cutting, {S} steps per tooth), over the limit of {max_steps:,}; it would take about "
            f"{estimated_seconds(n_steps, n_elements, engine):.0f} s and "
            f"{n_steps * 8 * 10 / 1e9:.1f} GB; shorten --x or raise --max-steps")
    y_discs = -depth + tables.z_mm             # Yw of each disc (tool tip at Yw = -a)
    ref_y = -0.5 * depth if reference_y_mm is None else float(reference_y_mm)
    dref = int(np.argmin(np.abs(y_discs - ref_y)))
    # the time step against the highest mode: the free wall's, and the supported system's
    names = [f"mode {r + 1}" for r in range(wall.n_modes)]
    check_time_step(wall.natural_frequency_Hz, dt, names=names, steps_per_tooth=S)
    x_of_step = x_start_mm + direction * speed * dt * (np.arange(n_steps) + 0.5)
    supported = head is not None
    head_y = (ref_y if head is None or head.height_mm is None else float(head.height_mm))
    fixed_x = None
    if supported and head.motion == "fixed":
        fixed_x = 0.5 * (x_start_mm + x_stop_mm) if head.fixed_x_mm is None else float(head.fixed_x_mm)
    # segment boundaries: shape updates along the pass and control periods
    bounds = {0, n_steps}
    moving = not wall.uniform
    if moving:
        seg_steps = max(1, int(round(segment_mm / (speed * dt))))
        bounds.update(range(0, n_steps, seg_steps))
    if controller is not None:
        ctrl_steps = max(1, int(round(float(controller.period_s) / dt)))
        bounds.update(range(0, n_steps, ctrl_steps))
    bounds = sorted(bounds)
    # outputs
    out = {name: np.zeros(n_steps) for name in ("fy", "fx", "fs", "wref", "ws")}
    out_contact = np.zeros(n_steps, dtype=np.bool_)
    out_lost = np.zeros(n_steps, dtype=np.int64)
    out_engaged = np.zeros(n_steps, dtype=np.int64)
    push_hist = np.zeros(n_steps)
    m_max = n_steps // S + 2
    gen_w = np.full((tables.n_discs, m_max), np.nan)
    gen_t = np.full((tables.n_discs, m_max), np.nan)
    gen_flute = np.full((tables.n_discs, m_max), -1, dtype=np.int64)
    gen_count = np.zeros(tables.n_discs, dtype=np.int64)
    x = np.zeros(2 * wall.n_modes)
    surf = np.zeros((tables.n_discs, nb))
    lag_bins = np.rint(tables.lag_rad / (omega * dt)).astype(np.int64)
    if initial_state is not None:
        x[:] = np.asarray(initial_state, dtype=float).reshape(2 * wall.n_modes)
    flute_bins = np.rint(tables.flute_rad / (omega * dt)).astype(np.int64)
    limit = DIVERGENCE_FACTOR * (radial + cut.feed_mm_per_tooth)
    A_free = np.block([[np.zeros((wall.n_modes, wall.n_modes)), np.eye(wall.n_modes)],
                       [-np.diag(wall.omega_rad_per_s**2), -np.diag(2 * wall.damping_ratio * wall.omega_rad_per_s)]])
    phi_f, gam_f = zoh_matrices(A_free, np.vstack([np.zeros((wall.n_modes,) * 2), np.eye(wall.n_modes)]), dt)
    kernel = run_segment_numba if engine == "numba" else run_segment_numpy
    k_s = head.stiffness_N_per_mm if supported else 0.0
    c_s = head.damping_Ns_per_mm if supported else 0.0
    push = 0.0
    if supported:
        s_first = np.asarray(wall.head_shape_at(fixed_x if fixed_x is not None else float(x_of_step[0]), head_y), dtype=float)
        push = head.initial_push_mm(float(np.sum(s_first**2 / wall.omega_rad_per_s**2)))
    cache = {}
    checked_support = False
    diverged_step = -1
    shapes = shape_s = dshapes = None
    end_x = end_shapes = None
    if initial_state is None:
        x[:], surf[:] = _periodic_start(wall, tables, x_of_step[0], y_discs, dref, fixed_x, head_y, k_s, c_s, push,
                                        supported, omega, dt, S, nb, lag_bins, flute_bins, phi_f, gam_f)
    for a, b in zip(bounds[:-1], bounds[1:]):
        x_mid = float(x_of_step[(a + b - 1) // 2])
        if shapes is None or moving:
            # the shapes at the discs vary linearly over the segment (continuous along the pass); the head's
            # shape, which enters the coupled transition matrices, is the segment's middle one
            # (clipped to the pass: n_steps * dt rounds up past its end by less than one step)
            x_a, x_b = (x_start_mm + direction * min(speed * dt * k, length) for k in (a, b))
            # a segment starts where the previous one ended: its shapes there are reused (FE shapes are costly)
            start_shapes = end_shapes if end_shapes is not None and end_x == x_a else _disc_shapes(wall, x_a, y_discs)
            end_x, end_shapes = x_b, _disc_shapes(wall, x_b, y_discs)
            shapes = np.ascontiguousarray(start_shapes)
            dshapes = (end_shapes - shapes) / (b - a)
            sx = fixed_x if fixed_x is not None else x_mid
            shape_s = np.ascontiguousarray(wall.head_shape_at(sx, head_y), dtype=float)
        key = shape_s.tobytes()
        if supported and key not in cache:
            A_c, phi_c, gam_c = _coupled_matrices(wall, shape_s, k_s, c_s, dt)
            cache = {key: (phi_c, gam_c)}
            if not checked_support:
                f_c = np.abs(np.linalg.eigvals(A_c)) / (2 * math.pi)
                check_time_step([f_c.max()], dt, names=["the supported wall's highest mode (wall + head contact)"],
                                steps_per_tooth=S)
                checked_support = True
        phi_c, gam_c = cache[key] if supported else (phi_f, gam_f)
        if controller is not None and a > 0:
            prev = slice(max(0, a - ctrl_steps), a)
            measurement = {"support_force_N": float(np.mean(out["fs"][prev])),
                           "sle_mm": _period_sle(gen_w, gen_t, gen_count, dref, prev.start * dt, a * dt),
                           "cutting_force_N": float(np.mean(out["fy"][prev])),
                           "time_s": a * dt, "x_mm": float(x_of_step[a - 1])}
            push = float(controller.push_mm(measurement))
        push_hist[a:b] = push
        diverged_step = kernel(a, b - a, dt, omega, nb, phi_f, gam_f, phi_c, gam_c, shapes, dshapes, shape_s, k_s, c_s,
                               push, bool(supported and head.unilateral), bool(supported), tables.lag_rad, lag_bins,
                               tables.flute_rad, flute_bins, tables.feed_mm, tables.rho_mm,
                               tables.radius_offset_mm, tables.mid_sin_k, tables.at, tables.al, tables.bt,
                               tables.bl, tables.start_rad, tables.exit_rad, tables.generation_rad, dref, limit, x,
                               surf, gen_count, out["fy"], out["fx"], out["fs"], out["wref"], out["ws"],
                               out_contact, out_lost, out_engaged, gen_w, gen_t, gen_flute)
        if progress is not None:
            progress(b / n_steps)
        if diverged_step >= 0:
            break
    end = n_steps if diverged_step < 0 else diverged_step + 1
    time = np.arange(end) * dt
    warnings = []
    diverged_at = None
    if diverged_step >= 0:
        diverged_at = {"time_s": float(time[-1]), "x_mm": float(x_of_step[end - 1]),
                       "limit_mm": limit}
        warnings.append(f"the simulation diverged at t = {time[-1]:.4g} s (x = {x_of_step[end - 1]:.4g} mm): the wall "
                        f"moved more than {limit:g} mm, a numerical blow-up, not chatter (the tool would have left the "
                        "cut long before); check the modes' units and damping, or take more steps per tooth")
    engaged = out_engaged[:end]
    left = np.divide(out_lost[:end], engaged, out=np.zeros(end), where=engaged > 0)
    surface_x, surface = _surface(gen_w, gen_t, gen_count, N, x_start_mm, direction, speed, x_step_mm, length)
    verdict = detect_chatter(out["wref"][:end], dt, S, tooth_period)
    lost_contact = (~out_contact[:end]) if supported else np.zeros(end, dtype=bool)
    contact_lost_mm = _contact_intervals(x_of_step[:end], lost_contact)
    if supported and contact_lost_mm:
        warnings.append(f"the support head lost contact over {len(contact_lost_mm)} stretch(es) of the pass, first at "
                        f"x = {contact_lost_mm[0][0]:.4g} mm (the wall moved back toward the tool by more than the "
                        "preload's compression)")
    return PassResult(
        time_s=time, x_mm=x_of_step[:end], force_y_N=out["fy"][:end], force_x_N=out["fx"][:end],
        support_force_N=out["fs"][:end], wall_at_cut_mm=out["wref"][:end], wall_at_head_mm=out["ws"][:end],
        in_contact=out_contact[:end] if supported else np.zeros(end, dtype=bool), push_mm=push_hist[:end],
        left_cut_fraction=left, surface_x_mm=surface_x, surface_y_mm=y_discs, surface_sle_mm=surface,
        events={"time_s": gen_t, "sle_mm": gen_w, "flute": gen_flute, "count": gen_count},
        chatter=verdict, diverged=diverged_step >= 0, diverged_at=diverged_at, contact_lost_mm=contact_lost_mm,
        supported=supported, steps_per_tooth=S, dt_s=dt, tooth_period_s=tooth_period, n_discs=tables.n_discs,
        engine=engine, reference_y_mm=float(y_discs[dref]), warnings=warnings,
        inputs={"rpm": rpm, "axial_depth_mm": depth, "radial_depth_mm": radial, "x_start_mm": x_start_mm,
                "x_stop_mm": x_stop_mm, "feed_mm_per_tooth": cut.feed_mm_per_tooth, "flutes": N,
                "wall": wall.source, "support": head.as_dict() if supported else None,
                "controller": getattr(controller, "name", None) if controller is not None else None})


#: The start's seed: a modal displacement of this fraction of the steady vibration's peak-to-peak at the
#: reference disc, so that an unstable cut shows itself within a few hundred teeth (a start exactly on the
#: periodic orbit would wait for rounding errors to grow). [-]
SEED_FRACTION = 1e-3


def _periodic_start(wall, tables, x0, y_discs, dref, fixed_x, head_y, k_s, c_s, push, supported, omega, dt, S, nb,
                    lag_bins, flute_bins, phi_f, gam_f):
    """State and surface memory of the nominal cut's periodic steady state, plus a small seed.

    The pass starts as if the tool had been cutting for a long time at the nominal chip: the exact
    tooth-periodic solution of the discretised system (x_0 = (I - Phi^S)^-1 sum_k Phi^(S-1-k) Gamma Q_k,
    with the head in contact if there is one), and the surface memory the flutes ahead left on that
    orbit. A stable cut stays on it (the seed decays); an unstable one leaves it. The entry of a tool
    into the wall is not simulated: starting from rest would bend the wall away in the first tooth,
    and near the exit, where the chip c sin(phi) is thinnest, the material that tooth left would take
    hundreds of teeth to come back into the cut (the radial chip model's memory there is long).
    """
    n = wall.n_modes
    shapes0 = _disc_shapes(wall, float(x0), y_discs)
    dphi = omega * dt
    base = (flute_bins[:, None] - lag_bins[None, :]) % nb
    offset = (lag_bins * dphi - tables.lag_rad)[None, :]
    k = np.arange(S)[:, None, None]
    bins = (base[None] + k) % nb                                             # (S, J, D)
    phi = np.mod((bins + 0.5) * dphi + offset[None], 2.0 * math.pi)
    u = tables.feed_mm[None, :, None] * np.sin(phi)
    cutting = ((phi > tables.start_rad) & (phi <= tables.exit_rad)
               & (u * tables.mid_sin_k[None, None, :] + tables.rho_mm[None, :, None] > 0))
    ft = tables.at[None, None, :] * u + tables.bt[None]
    lat = tables.al[None, None, :] * u + tables.bl[None]
    force = np.where(cutting, ft * np.sin(phi) - lat * np.cos(phi), 0.0).sum(axis=1)   # (S, D)
    modal = force @ shapes0                                                  # (S, n)
    phi_m, gam_m = phi_f, gam_f
    if supported:
        s0 = np.asarray(wall.head_shape_at(fixed_x if fixed_x is not None else float(x0), head_y), dtype=float)
        _, phi_m, gam_m = _coupled_matrices(wall, s0, k_s, c_s, dt)
        modal = modal - s0[None, :] * (k_s * push)
    # x_S = Phi^S x_0 + sum_k Phi^(S-1-k) Gamma Q_k = x_0
    acc = np.zeros(2 * n)
    power = np.eye(2 * n)
    for q in modal:          # S small matrix-vector products, once per pass
        acc = phi_m @ acc + gam_m @ q
        power = phi_m @ power
    x0_state = np.linalg.solve(np.eye(2 * n) - power, acc)
    states = np.empty((S, 2 * n))
    state = x0_state
    for i in range(S):
        states[i] = state
        state = phi_m @ state + gam_m @ modal[i]
    w = states[:, :n] @ shapes0.T                                            # (S, D)
    v = states[:, n:] @ shapes0.T
    wm = w + 0.5 * dt * v
    surf = np.zeros((tables.n_discs, nb))
    disc = np.broadcast_to(np.arange(tables.n_discs)[None, None, :], bins.shape)
    # one tooth before, every flute left the orbit's surface at its bins (the orbit repeats every tooth)
    surf[disc, bins] = (wm[:, None, :] * np.cos(phi))
    ref = w[:, dref]
    seed = SEED_FRACTION * float(np.ptp(ref))
    phi_ref = shapes0[dref]
    active = np.abs(phi_ref) > 0
    x0_state[:n][active] += seed / (np.count_nonzero(active) * phi_ref[active])
    return x0_state, surf


#: Height spacing at which FE mode shapes are evaluated and then interpolated to the discs: the
#: shapes vary over the wall's height (100 mm), so 1 mm of linear interpolation is exact to about
#: 1e-4 of them, and 100 discs cost 11 FE evaluations instead of 100. [mm]
SHAPE_HEIGHT_STEP_MM = 1.0


def _disc_shapes(wall, x_mm: float, y_discs: np.ndarray) -> np.ndarray:
    """Mode shapes at every disc (D, n) at the tool position ``x_mm``."""
    if wall.uniform or y_discs.size <= 12:
        return np.asarray(wall.shape_at(np.full(y_discs.size, float(x_mm)), y_discs), dtype=float)
    lo, hi = float(y_discs.min()), float(y_discs.max())
    grid = np.linspace(lo, hi, int(math.ceil((hi - lo) / SHAPE_HEIGHT_STEP_MM)) + 1)
    at_grid = np.asarray(wall.shape_at(np.full(grid.size, float(x_mm)), grid), dtype=float)
    return np.stack([np.interp(y_discs, grid, at_grid[:, r]) for r in range(wall.n_modes)], axis=1)


def _period_sle(gen_w, gen_t, gen_count, d, t0, t1) -> float:
    """Mean SLE the reference disc generated in [t0, t1), nan if none. [mm]"""
    m = int(gen_count[d])
    t = gen_t[d, :m]
    sel = (t >= t0) & (t < t1)
    return float(np.mean(gen_w[d, :m][sel])) if np.any(sel) else float("nan")


def _surface(gen_w, gen_t, gen_count, flutes, x_start, direction, speed, x_step, length):
    """Per revolution the deepest flute's surface, binned along X (PassResult docstring)."""
    n_discs = gen_w.shape[0]
    n_bins = max(1, int(math.ceil(length / x_step - 1e-9)))
    edges_x = np.arange(n_bins + 1) * x_step
    total = np.zeros((n_bins, n_discs))
    count = np.zeros((n_bins, n_discs))
    for d in range(n_discs):  # one vectorised pass per disc (discs generate at their own instants)
        m = int(gen_count[d]) // flutes * flutes
        if m == 0:
            continue
        per_rev = np.min(gen_w[d, :m].reshape(-1, flutes), axis=1)
        t_rev = np.mean(gen_t[d, :m].reshape(-1, flutes), axis=1)
        where = np.clip(np.searchsorted(edges_x, speed * t_rev, side="right") - 1, 0, n_bins - 1)
        np.add.at(total[:, d], where, per_rev)
        np.add.at(count[:, d], where, 1.0)
    sle = np.divide(total, count, out=np.full(total.shape, np.nan), where=count > 0)
    centres = x_start + direction * np.minimum(edges_x[:-1] + 0.5 * x_step, length)
    return centres, sle
