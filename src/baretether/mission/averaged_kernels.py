"""The averaged (semi-analytic) deorbiting model: mean elements under orbit- and day-averaged
perturbations (issue 15; BETsMA's circular model, manual §0.4.1.3, is its e = 0 case).

The state is the angular-momentum vector h = r × v and the eccentricity (Laplace) vector
e = v × h/μ − r̂ of the mean orbit, plus the cut probability N_c. For a perturbing acceleration f
(Gauss's equations in vector form, e.g. Vallado, *Fundamentals of Astrodynamics*, §9.4;
Battin §10.2)

    dh/dt = r × f,       de/dt = (f × h + v × (r × f)) / μ,       a = h² / (μ (1 − e²)),

which, unlike the classical-element forms, are regular at e = 0 and i = 0. Their averages are taken

- over the orbit in eccentric anomaly E (time weight dM/2π = (1 − e cos E) dE/2π; the trapezoid
  rule on N_ANOMALY nodes, spectrally accurate for a periodic integrand), and
- over one day of Earth rotation under the (nearly fixed) orbit plane, N_ROTATION times from the
  step's start: E_m and n_e depend on where the orbit lies over the rotating Earth (the tilted,
  offset geomagnetic field; the ionosphere's geographic structure), so an average over the orbit
  alone would depend on the longitude where the run happens to start.

J2 enters through its secular rates in mean elements (manual eqs. 66–67): the orbit turns about
the Earth's axis at dΩ/dt = −(3/2) J2 (R_E/p)² n cos i and its perigee advances in the plane at
dω/dt = (3/4) J2 (R_E/p)² n (5 cos² i − 1), i.e. dh/dt = Ω̇ ẑ × h, de/dt = Ω̇ ẑ × e + ω̇ ĥ × e.
Drag and the tether's Lorentz force enter the numerical average together, with every model of
:func:`baretether.mission.perturbations.evaluate` (the one force kernel).

Integration: Bogacki–Shampine 3(2) (the pair of scipy's RK23) with an error control on the state
(relative on |h|, absolute on e), ``numerics.tolerance``; steps of hours to days, at most
``numerics.step`` seconds. J2's secular part is split off (Strang): each step turns the orbit
exactly by half its Ω̇ dt and ω̇ dt before and after the Runge–Kutta step of the other rates.
Within a step the environment's time is held at the step's start (the day of solar indices
sampled and the Sun's place), so the error control sees the smooth
state-dependence only and not the day-to-day jumps of the recorded indices, which no step size
can integrate more accurately than sampling them; the maximum step is the sampling interval of
the environment (5 days by default, as the node spacing of BETsMA's circular model was).

The stop (final perigee altitude a(1 − e) − R_E) is located by regula falsi on the last step's
length, to 1 m. The mission's elements are osculating; with J2 on, the initial mean elements are
the average of the osculating h and e over one J2-only orbit centred on the start (the
first-order mean elements), so that the J2 short-period terms (up to (3/2) J2 R_E²/a sin² i ≈ 8 km
in a at 800 km, 71°) do not offset the start.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from baretether.constants import (
    EARTH_RADIUS_M,
    J2_EARTH,
    MU_EARTH_M3_S2,
    SECONDS_PER_DAY,
    SECONDS_PER_YEAR,
)
from baretether.environment.magnetic import synthesis_workspace
from baretether.environment.sun import in_sunlight
from baretether.environment.time import inclination_of
from baretether.jit import njit
from baretether.mission import diagnostics as dg
from baretether.mission import perturbations as pt
from baretether.mission import status as st
from baretether.mission.context import INCLINATION_UPDATE_RAD
from baretether.numerics import rk, roots

N_ANOMALY = 16
N_ROTATION = 8
"""128 samples an average. Against 24 × 12 (288) the seven cases of docs/validation.md moved
by −0.24 … +0.37 % (as much as which days of indices the steps sample moves them), at 2.25×
less cost (issue 15's 25-year target)."""
PROFILE_ANOMALY, PROFILE_ROTATION = 24, 12
"""The optimization module's daily profiles keep BETsMA's 24 × 12 samples (f_τ resolves 1/288)."""
MIN_STEP_S = 60.0
"""The error control's shortest step: a step this short is accepted whatever its error (the
rates jump where a schedule switches the emitter, e.g. altitude keeping)."""
CHUNK_DAYS = 30.0
"""Simulated days between two returns to Python (progress, cut-rate table, window)."""
STOP_GAP_TOLERANCE_M = 1.0

N_Y = 7  # h (3), e (3), N_c
# history rows: t, y, step, then the averaged diagnostics
ROW_T, ROW_Y, ROW_STEP, ROW_DIAG = 0, 1, 1 + N_Y, 2 + N_Y
N_FIELDS = dg.N_AVERAGED_FIELDS
"""The averaged fields kept per row (:data:`baretether.mission.diagnostics.AVERAGED_COLUMNS`):
one slot per diagnostic, averaged as the registry says, then da/dt."""
N_ROW = ROW_DIAG + N_FIELDS


class MeanOrbit(NamedTuple):
    """The mean orbit of an averaged state: a [m], e, and the perifocal unit vectors P (to the
    perigee; to the ascending node when e = 0), Q (90° ahead in the plane), W (along h)."""

    a: float
    e: float
    P: tuple[float, float, float]
    Q: tuple[float, float, float]
    W: tuple[float, float, float]


@njit(cache=True)
def mean_orbit(y: np.ndarray) -> MeanOrbit:
    """a, e and the perifocal frame of the state y = (h, e, N_c) (module doc)."""
    hx, hy, hz = y[0], y[1], y[2]
    hn = math.sqrt(hx * hx + hy * hy + hz * hz)
    wx, wy, wz = hx / hn, hy / hn, hz / hn
    ex, ey, ez = y[3], y[4], y[5]
    e = math.sqrt(ex * ex + ey * ey + ez * ez)
    a = hn * hn / (MU_EARTH_M3_S2 * (1.0 - e * e))
    if e > 1e-12:
        px, py, pz = ex / e, ey / e, ez / e
    else:  # no perigee: measure from the ascending node ẑ × ŵ (or x̂ in the equator)
        nn = math.sqrt(wx * wx + wy * wy)
        px, py, pz = (-wy / nn, wx / nn, 0.0) if nn > 1e-12 else (1.0, 0.0, 0.0)
    qx, qy, qz = wy * pz - wz * py, wz * px - wx * pz, wx * py - wy * px
    return MeanOrbit(a, e, (px, py, pz), (qx, qy, qz), (wx, wy, wz))


@njit(cache=True)
def orbit_point(orbit: MeanOrbit, E: float, j2: bool, r: np.ndarray, v: np.ndarray) -> float:
    """Fill r, v at eccentric anomaly E of the mean orbit (with ``j2``, r moved radially by the
    J2 short-period radius, :func:`j2_radius_offset`); return the time weight 1 − e cos E
    (dM/dE)."""
    a, e = orbit.a, orbit.e
    cE, sE = math.cos(E), math.sin(E)
    root = math.sqrt(1.0 - e * e)
    one_minus = 1.0 - e * cE
    speed = math.sqrt(MU_EARTH_M3_S2 / a) / one_minus
    for c in range(3):
        r[c] = a * ((cE - e) * orbit.P[c] + root * sE * orbit.Q[c])
        v[c] = speed * (-sE * orbit.P[c] + root * cE * orbit.Q[c])
    if j2:
        rn = a * one_minus
        scale = 1.0 + j2_radius_offset(a * (1.0 - e * e), orbit.W[2], r[2] / rn) / rn
        r[0], r[1], r[2] = r[0] * scale, r[1] * scale, r[2] * scale
    return one_minus


@njit(cache=True)
def j2_radius_offset(p: float, cos_i: float, sin_latitude: float) -> float:
    """The first-order J2 short-period radius of a near-circular orbit [m], actual minus mean
    (semi-latus rectum p, inclination i, at the point of latitude sin φ = z/r = sin i sin u):

        δr = (J2 R_E²/p) [(3/4)(3 sin² i − 2) + (1/4) sin² i cos 2u]
           = (J2 R_E²/p) [(5/2) sin² i − 3/2 − (1/2) sin² φ]

    Its orbit average, −(3/2)(J2 R_E²/p)(1 − (3/2) sin² i), is the known offset of the mean
    radius of a J2 orbit from its mean semi-major axis: +4.6 km at 720 km and 92°, where n_e's
    scale height makes it a 2 % change of the tether current (tests/mission/test_averaged.py
    checks both terms against a numerical J2 orbit)."""
    sin2_i = 1.0 - cos_i * cos_i
    return J2_EARTH * EARTH_RADIUS_M**2 / p * (2.5 * sin2_i - 1.5 - 0.5 * sin_latitude**2)


@njit(cache=True)
def anomaly_node(j: int, k: int, n_anomaly: int = N_ANOMALY, n_rotation: int = N_ROTATION):
    """E of node k at rotation sample j: the n_anomaly nodes shifted by j/n_rotation of their
    spacing, so that the whole average samples n_anomaly × n_rotation distinct phases (a sharp
    feature along the orbit, such as the equatorial ionization crests, is then resolved at
    2.8°, not at the 22.5° of one ring of nodes)."""
    return 2.0 * math.pi * (k + j / n_rotation) / n_anomaly


@njit(cache=True)
def j2_secular_rates(a: float, e: float, cos_i: float) -> tuple[float, float]:
    """(dΩ/dt, dω/dt) [rad/s] of J2 in mean elements (manual eqs. 66–67)."""
    p = a * (1.0 - e * e)
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    k = J2_EARTH * (EARTH_RADIUS_M / p) ** 2 * n
    return -1.5 * k * cos_i, 0.75 * k * (5.0 * cos_i * cos_i - 1.0)


@njit(cache=True)
def averaged_rates(
    t_env: float,
    y: np.ndarray,
    p: pt.ForceParameters,
    j2: bool,
    env: pt.KernelEnvironment,
    work: np.ndarray,
    diag: np.ndarray,
    fields: np.ndarray,
    with_fields: bool,
    secular: bool = True,
) -> np.ndarray:
    """dy/dt of y = (h, e, N_c) averaged over the orbit (N_ANOMALY nodes in E) and N_ROTATION
    times of the day from ``t_env`` (module doc); ``p`` must have J2 off: with ``j2`` the
    samples lie on the J2 short-period radius, and (``secular``) J2's secular rates are added
    (the integrator leaves them out and turns the orbit exactly, :func:`j2_turn`). With
    ``with_fields`` also the averaged diagnostics into ``fields`` (:func:`accumulate_fields`)."""
    orbit = mean_orbit(y)
    a = orbit.a
    r = np.empty(3)
    v = np.empty(3)
    hx, hy, hz = y[0], y[1], y[2]
    dh0 = dh1 = dh2 = de0 = de1 = de2 = power = cut = 0.0
    counts = np.zeros(dg.N_DIAG)  # samples counted by the plain means of the fields
    if with_fields:
        fields[:] = 0.0
    norm = 1.0 / (N_ANOMALY * N_ROTATION)
    for j in range(N_ROTATION):
        t = t_env + j * (SECONDS_PER_DAY / N_ROTATION)
        for k in range(N_ANOMALY):
            w = orbit_point(orbit, anomaly_node(j, k), j2, r, v) * norm
            f0, f1, f2 = pt.evaluate(t, r, v, p, work, env, diag)
            # r × f
            c0 = r[1] * f2 - r[2] * f1
            c1 = r[2] * f0 - r[0] * f2
            c2 = r[0] * f1 - r[1] * f0
            dh0 += w * c0
            dh1 += w * c1
            dh2 += w * c2
            # f × h + v × (r × f)
            de0 += w * ((f1 * hz - f2 * hy) + (v[1] * c2 - v[2] * c1))
            de1 += w * ((f2 * hx - f0 * hz) + (v[2] * c0 - v[0] * c2))
            de2 += w * ((f0 * hy - f1 * hx) + (v[0] * c1 - v[1] * c0))
            power += w * (f0 * v[0] + f1 * v[1] + f2 * v[2])
            cut += w * diag[dg.DIAG.cut_rate_per_m_yr]
            if with_fields:
                # evaluate skips the Sun where nothing depends on it: the average does not
                diag[dg.DIAG.sunlit] = 1.0 if in_sunlight(r, t) else 0.0
                accumulate_fields(fields, counts, diag, w)
    if with_fields:
        finish_fields(fields, counts)
    out = np.empty(N_Y)
    out[0], out[1], out[2] = dh0, dh1, dh2
    out[3], out[4], out[5] = de0 / MU_EARTH_M3_S2, de1 / MU_EARTH_M3_S2, de2 / MU_EARTH_M3_S2
    out[6] = p.length_m * cut / SECONDS_PER_YEAR
    if j2 and secular:
        W = orbit.W
        raan_rate, argp_rate = j2_secular_rates(a, orbit.e, W[2])
        ex, ey, ez = y[3], y[4], y[5]
        out[0] += raan_rate * -hy  # Ω̇ ẑ × h
        out[1] += raan_rate * hx
        out[3] += raan_rate * -ey + argp_rate * (W[1] * ez - W[2] * ey)  # + ω̇ ĥ × e
        out[4] += raan_rate * ex + argp_rate * (W[2] * ex - W[0] * ez)
        out[5] += argp_rate * (W[0] * ey - W[1] * ex)
    if with_fields:
        fields[dg.F_DA_DT] = 2.0 * a * a * power / MU_EARTH_M3_S2  # da/dt from the energy rate
    return out


@njit(cache=True)
def accumulate_fields(fields: np.ndarray, counts: np.ndarray, diag: np.ndarray, w: float) -> None:
    """Add one sample (time weight w) of the diagnostics to the averaged fields, each as the
    registry's averaging code says (:mod:`baretether.mission.diagnostics`)."""
    flowing = diag[dg.DIAG.I_av_A] != 0.0
    for k in range(dg.N_DIAG):
        mode = dg.AVERAGING[k]
        x = diag[k]
        if mode == dg.AVG_MEAN:
            fields[k] += w * x
        elif mode == dg.AVG_MAX:
            fields[k] = max(fields[k], x)
        elif mode == dg.AVG_FLOW_MEAN:
            if flowing:
                fields[k] += x
                counts[k] += 1.0
        elif mode == dg.AVG_FINITE_MEAN and math.isfinite(x):
            fields[k] += x
            counts[k] += 1.0


@njit(cache=True)
def finish_fields(fields: np.ndarray, counts: np.ndarray) -> None:
    """Turn the plain sums of :func:`accumulate_fields` into means (their empty values where no
    sample counted)."""
    for k in range(dg.N_DIAG):
        mode = dg.AVERAGING[k]
        if mode == dg.AVG_FLOW_MEAN:
            fields[k] = fields[k] / counts[k] if counts[k] > 0 else dg.FLOW_MEAN_EMPTY
        elif mode == dg.AVG_FINITE_MEAN:
            fields[k] = fields[k] / counts[k] if counts[k] > 0 else math.inf


@njit(cache=True)
def mean_inclination(y: np.ndarray) -> float:
    """The mean orbit's inclination [rad], from its h = y[0:3]."""
    return inclination_of(y[2] / math.sqrt(y[0] ** 2 + y[1] ** 2 + y[2] ** 2))


@njit(cache=True)
def stop_gap(y: np.ndarray, r_stop: float, j2: bool) -> float:
    """How far the orbit is from the stop [m], ≤ 0 once reached: the perigee radius a(1 − e)
    above ``r_stop`` (with ``j2``, the lowest actual radius: plus the J2 short-period radius at
    its lowest, where sin² φ = sin² i, as DROMO stops on the actual radius)."""
    orbit = mean_orbit(y)
    gap = orbit.a * (1.0 - orbit.e) - r_stop
    if j2:
        cos_i = orbit.W[2]
        gap += j2_radius_offset(orbit.a * (1.0 - orbit.e**2), cos_i, math.sqrt(1.0 - cos_i**2))
    return gap


@njit(cache=True)
def _bs3(t_env, y, h, k1, p, j2, env, work, diag, fields):
    """One Bogacki–Shampine 3(2) step (numerics.rk) of length h from y (k1 = rates at y) of the
    rates without J2's secular part: (y_new, error)."""
    c = rk.BS3_C
    k2 = averaged_rates(t_env, y + c[1] * h * k1, p, j2, env, work, diag, fields, False, False)
    k3 = averaged_rates(t_env, y + c[2] * h * k2, p, j2, env, work, diag, fields, False, False)
    y_new = rk.bs3_solution(y, h, k1, k2, k3)
    k4 = averaged_rates(t_env, y_new, p, j2, env, work, diag, fields, False, False)
    return y_new, rk.bs3_error(h, k1, k2, k3, k4)


@njit(cache=True)
def j2_turn(y: np.ndarray, dt: float) -> np.ndarray:
    """y after dt of J2's secular motion alone, exactly: h and e turned about ẑ by Ω̇ dt, then e
    about ĥ by ω̇ dt (Rodrigues' formula). a, e, i — and so the rates — do not change under it,
    so the turn is exact; integrating it within the Runge–Kutta steps instead let |h| drift by
    ~2e-7 a step (300 m of a in 180 days at 780 km, measured), a bias a natural decay of decades
    cannot afford."""
    orbit = mean_orbit(y)
    raan_rate, argp_rate = j2_secular_rates(orbit.a, orbit.e, orbit.W[2])
    out = y.copy()
    c, s = math.cos(raan_rate * dt), math.sin(raan_rate * dt)
    for k in (0, 3):  # about ẑ
        x, yy = y[k], y[k + 1]
        out[k], out[k + 1] = c * x - s * yy, s * x + c * yy
    wx, wy, wz = orbit.W
    wx, wy = c * wx - s * wy, s * wx + c * wy
    c, s = math.cos(argp_rate * dt), math.sin(argp_rate * dt)
    ex, ey, ez = out[3], out[4], out[5]
    cx, cy, cz = wy * ez - wz * ey, wz * ex - wx * ez, wx * ey - wy * ex  # ŵ × e (e ⟂ ŵ)
    out[3], out[4], out[5] = c * ex + s * cx, c * ey + s * cy, c * ez + s * cz
    return out


@njit(cache=True)
def _split_step(t_env, y, h, j2, p, env, work, diag, fields, with_fields):
    """One step of length h, Strang-split: half of J2's secular turn, a BS3 step of the other
    averaged rates (k1 with the fields when ``with_fields``), the other half of the turn.
    Returns (y_new, error)."""
    y_half = j2_turn(y, 0.5 * h) if j2 else y
    k1 = averaged_rates(t_env, y_half, p, j2, env, work, diag, fields, with_fields, False)
    y_mid, err = _bs3(t_env, y_half, h, k1, p, j2, env, work, diag, fields)
    return (j2_turn(y_mid, 0.5 * h) if j2 else y_mid), err


@njit(cache=True)
def _error_norm(err: np.ndarray, y: np.ndarray, tolerance: float) -> float:
    """The step's error against the tolerance (≤ 1 to accept): relative on the vector h, absolute
    on the vector e (numerics.rk.error_ratio over the two 3-vectors; N_c is not controlled)."""
    scale = np.empty(2)
    scale[0] = math.sqrt(y[0] ** 2 + y[1] ** 2 + y[2] ** 2)
    scale[1] = 1.0
    return rk.error_ratio(err, scale, 3, tolerance)


class AveragedControl(NamedTuple):
    """How :func:`integrate` steps: BS3 with relative ``tolerance``, steps of at most
    ``max_step_s``, a row every ``save_every`` steps, J2's secular turn and short-period radius
    with ``j2``."""

    tolerance: float
    max_step_s: float
    save_every: int
    j2: bool


class AveragedStops(NamedTuple):
    """When :func:`integrate` returns: at ``t_limit`` (the chunk's end), at the final radius
    ``radius_m`` (the lowest actual radius), when the inclination leaves 0.5° around
    ``inclination_ref_rad`` (the cut-rate table's), or near the environment window's end
    ``t_window``, or when the accumulated cut number N_c reaches ``cut_threshold`` (the drawn
    cut of a compliance sample; ∞: never)."""

    t_limit: float
    t_window: float
    radius_m: float
    inclination_ref_rad: float
    cut_threshold: float = math.inf


@njit(cache=True, nogil=True)  # long: other threads run meanwhile
def integrate(
    t: float,
    y: np.ndarray,
    h: float,
    steps: int,
    control: AveragedControl,
    p: pt.ForceParameters,
    env: pt.KernelEnvironment,
    stop: AveragedStops,
    rows: np.ndarray,
):
    """Adaptive BS3 steps from (t, y) (y updated in place) until ``stop.t_limit``
    (st.CHUNK), the stop (st.FINAL_ALTITUDE, the last step ending on it), an inclination
    change of 0.5° (st.INCLINATION: the cut-rate table is renewed) or the environment
    window's end (st.WINDOW), or the cut (st.CUT: N_c = ``stop.cut_threshold``, the
    last step shortened to end on it, N_c being linear in time within a step to second order).
    A mean orbit that becomes unbound or not finite ends it (st.DIVERGED: forces beyond
    the model, never a loop of minimum steps). A row (t, y, step, fields) is saved at the start
    of every ``control.save_every``-th step. Returns (t, next step, status, steps, rows saved)."""
    tolerance, max_step, save_every, j2 = control
    t_limit, t_window, r_stop, incl_ref, cut_threshold = stop
    work = synthesis_workspace()
    diag = np.zeros(dg.N_DIAG)
    fields = np.zeros(N_FIELDS)
    n = 0
    status = st.CHUNK
    while t < t_limit - 1e-6:
        save = steps % save_every == 0 and n < rows.shape[0]
        while True:
            hh = min(h, max_step, t_limit - t)
            y_new, err = _split_step(t, y, hh, j2, p, env, work, diag, fields, save)
            ratio = _error_norm(err, y, tolerance)
            if ratio <= 1.0 or hh <= MIN_STEP_S:
                break
            h = max(hh * rk.step_factor(ratio, -1.0 / 3.0), MIN_STEP_S)
        if save:  # the fields are those of the step's first stage (half a J2 turn ahead)
            rows[n, ROW_T] = t
            rows[n, ROW_Y : ROW_Y + N_Y] = y
            rows[n, ROW_STEP] = hh
            rows[n, ROW_DIAG:] = fields
            n += 1
        gap1 = stop_gap(y_new, r_stop, j2)
        if gap1 <= 0.0:
            hh, y_new = _step_to_stop(t, y, hh, stop_gap(y, r_stop, j2), gap1, r_stop, p, j2,
                                      env, work, diag, fields)  # fmt: skip
            status = st.FINAL_ALTITUDE
        h_next = hh * rk.step_factor(ratio, -1.0 / 3.0)
        if status != st.FINAL_ALTITUDE and y_new[N_Y - 1] >= cut_threshold:
            hh, y_new = _step_to_cut(t, y, hh, y_new, cut_threshold, p, j2, env, work, diag,
                                     fields)  # fmt: skip
            status = st.CUT
        t += hh
        y[:] = y_new
        steps += 1
        h = h_next if status == st.CUT else hh * rk.step_factor(ratio, -1.0 / 3.0)
        if status in (st.FINAL_ALTITUDE, st.CUT):
            break
        e2 = y[3] * y[3] + y[4] * y[4] + y[5] * y[5]
        if not (e2 < 1.0 and math.isfinite(y[0] + y[1] + y[2])):  # NaN fails both
            status = st.DIVERGED
            break
        if abs(mean_inclination(y) - incl_ref) > INCLINATION_UPDATE_RAD:
            status = st.INCLINATION
            break
        if t + min(h, max_step) + SECONDS_PER_DAY > t_window:
            status = st.WINDOW
            break
    return t, h, status, steps, n


@njit(cache=True)
def _step_to_cut(t, y, h, y_end, threshold, p, j2, env, work, diag, fields):
    """(length, state) of the partial step from y on which N_c reaches ``threshold`` (to 1e-9
    of the step's increment): regula falsi with the Illinois modification, as
    :func:`_step_to_stop` (N_c's rate changes with the decaying orbit: a linear guess is off by
    a few % of the increment on steps of days)."""
    # the gap to the cut, threshold − N_c: > 0 before it, ≤ 0 once reached
    b = roots.start_bracket(0.0, h, threshold - y[N_Y - 1], threshold - y_end[N_Y - 1])
    y_hi = y_end
    tolerance = 1e-9 * (b.f_lo - b.f_hi)
    for _ in range(30):
        if roots.on_the_stop(b, tolerance, 1e-3, True):
            break
        s = roots.next_trial(b)
        y_s, _ = _split_step(t, y, s, j2, p, env, work, diag, fields, False)
        g_s = threshold - y_s[N_Y - 1]
        b = roots.narrowed(b, s, g_s)
        if g_s <= 0.0:
            y_hi = y_s
    return b.hi, y_hi


@njit(cache=True)
def _step_to_stop(t, y, h, gap0, gap1, r_stop, p, j2, env, work, diag, fields):
    """(length, state) of the partial step from y that ends on the stop, within a step of length
    h whose start is above it (gap0 > 0) and whose end is not (gap1 ≤ 0): regula falsi with the
    Illinois modification on the step length (the environment is held within the step, so the
    step's solution is smooth in its length)."""
    b = roots.start_bracket(0.0, h, gap0, gap1)
    y_hi, _ = _split_step(t, y, h, j2, p, env, work, diag, fields, False)
    for _ in range(60):
        if roots.on_the_stop(b, STOP_GAP_TOLERANCE_M, 1e-3, True):
            break
        s = roots.next_trial(b)
        y_s, _ = _split_step(t, y, s, j2, p, env, work, diag, fields, False)
        g_s = stop_gap(y_s, r_stop, j2)
        b = roots.narrowed(b, s, g_s)
        if g_s <= 0.0:
            y_hi = y_s
    return b.hi, y_hi


# -- the mission level ----------------------------------------------------------------------
