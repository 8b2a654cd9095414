"""Figures of a run (matplotlib), written as PNG and SVG.

The figures are :class:`matplotlib.figure.Figure` objects made without pyplot: no backend is
chosen or changed (a notebook keeps its own), no screen is needed, and nothing is kept in
pyplot's figure registry (no figure to close, no memory growing over a batch of plots)."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from matplotlib.figure import Figure

from baretether._fs import write_bytes_atomic
from baretether.mission.columns import FIGURE_PANELS, LOG_COLUMNS, panels
from baretether.physics.masses import MASS_BARS

if TYPE_CHECKING:
    from baretether.studies.drag_fit import DragFit
    from baretether.studies.study import Study


def _save(fig, stem: Path) -> list[Path]:
    import io

    paths = []
    for ext in ("png", "svg"):
        buffer = io.BytesIO()
        fig.savefig(buffer, format=ext, dpi=110)
        paths.append(write_bytes_atomic(stem.with_suffix(f".{ext}"), buffer.getvalue()))
        # the layout is solved: keep it for the SVG (constrained layout cost half of a save)
        fig.set_layout_engine("none")
    return paths


def _subplots(*grid: int, figsize: tuple[float, float], **options: Any):
    """(figure, axes) as ``pyplot.subplots`` makes them, with constrained layout, but a bare
    Figure (module doc)."""
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(*grid, **options)


def plot_design(result, stem_dir: Path) -> list[Path]:
    """The manual's Figs. 12–14 for an optimization: Π and m_c/M_s·t_d against the tape's
    length for each width (one colour each), and the design diagram (t_d, m_c/M_s, N_c over the
    length and w); the manual's abscissa L/h^{2/3} on the top axis (the thickness is the
    optimum's, so the two are proportional)."""
    import numpy as np

    t = result.table
    opt = result.optimum
    h_um = opt.get("thickness_um", float(result.thicknesses_um[0]))
    sel = (t["thickness_um"] == h_um) & result.chosen_rows()  # the optimum's design grid point
    x_opt = opt.get("optimal_L_over_h23")
    km_per_x = (h_um * 1e-6) ** (2.0 / 3.0) / 1e3  # L [km] = (L/h^{2/3}) h^{2/3} at this h
    l_opt = x_opt * km_per_x if x_opt else None
    length_label = f"tape length L [km]   (h = {h_um:g} µm)"
    colours = width_colours(result.widths_cm)
    paths: list[Path] = []
    for key, label, name in (
        ("Pi", r"$\Pi = N_c\, m_c/M_s$", "design_pi"),
        ("mass_ratio_x_time", r"$m_c/M_s \times t_d$ [days]", "design_mass_time"),
    ):
        fig, ax = _subplots(figsize=(7.5, 4.8))
        for w, colour in zip(result.widths_cm, colours, strict=True):
            rows = sel & (t["width_cm"] == w)
            ax.plot(t["length_km"][rows], t[key][rows], color=colour, label=f"w = {w:g} cm")
        if l_opt:
            ax.axvline(l_opt, color="k", ls="--", lw=1, label=f"optimum ({l_opt:.2f} km)")
        ax.set_xlabel(length_label)
        _paper_abscissa(ax, km_per_x)
        ax.set_ylabel(label)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        if len(result.widths_cm) <= LEGEND_WIDTHS:
            ax.legend(fontsize=7, ncol=2)
        else:  # one colour per width, read on a bar (a legend of 15 repeats nothing but is long)
            _width_bar(fig, ax, result.widths_cm)
            ax.legend(handles=[h for h in ax.get_lines() if h.get_linestyle() == "--"], fontsize=7)
        paths += _save(fig, stem_dir / name)
    if len(result.widths_cm) > 1 and len(result.lengths_km) > 1:
        xs = np.unique(t["L_over_h23"][sel])
        ws = result.widths_cm
        grid = {
            k: np.array(
                [
                    [t[k][sel & (t["width_cm"] == w) & (t["L_over_h23"] == x)][0] for x in xs]
                    for w in ws
                ]
            )
            for k in ("deorbit_time_days", "conductive_mass_ratio", "cut_probability")
        }

        def levels(values: np.ndarray) -> np.ndarray:
            """Log-spaced levels over the lower 80 % of the values (the long tail of short
            tethers would otherwise take every level)."""
            finite = values[np.isfinite(values) & (values > 0)]
            lo, hi = np.min(finite), np.percentile(finite, 80)
            return np.unique(np.round(np.geomspace(lo * 1.05, hi, 7), 3))

        fig, ax = _subplots(figsize=(8, 5.5))
        ls = xs * km_per_x
        c1 = ax.contour(
            ls, ws, grid["deorbit_time_days"], levels=levels(grid["deorbit_time_days"]), colors="C0"
        )
        # labels spaced along each line, fewer where three families cross
        ax.clabel(c1, c1.levels[::2], fmt="%.0f d", fontsize=7, inline_spacing=4)
        c2 = ax.contour(
            ls, ws, 100 * grid["conductive_mass_ratio"], levels=5, colors="C2", linestyles="dotted"
        )
        ax.clabel(c2, c2.levels[2:], fmt="%.2f %%", fontsize=7, inline_spacing=4)
        nc = 100 * grid["cut_probability"]
        c3 = ax.contour(ls, ws, nc, levels=levels(nc), colors="C3", linestyles="dashed")
        ax.clabel(c3, c3.levels[1::2], fmt="P_cut %.2g %%", fontsize=7, inline_spacing=4)
        target = opt.get("target_cut_probability")
        if target:
            ax.contour(ls, ws, grid["cut_probability"], levels=[target], colors="k", linewidths=2)
        if l_opt:
            ax.axvline(l_opt, color="k", ls="--", lw=1)
        if "width_cm" in opt and l_opt:
            ax.plot([l_opt], [opt["width_cm"]], "ko")
        ax.set_xlabel(length_label)
        _paper_abscissa(ax, km_per_x)
        ax.set_ylabel("width w [cm]")
        _diagram_legend(ax, target, "width_cm" in opt and bool(l_opt))
        ax.set_title(
            "Design diagram: deorbit time (solid), m_c/M_s (dotted), cut probability (dashed)"
        )
        paths += _save(fig, stem_dir / "design_diagram")
    if "pareto" in t:
        paths += plot_pareto(result, stem_dir / "design_pareto")
    return paths


def _diagram_legend(ax, target: float | None, chosen: bool) -> None:
    """The design diagram's key: its three families of lines, the target's, the design."""
    from matplotlib.lines import Line2D

    keys = [Line2D([], [], color="C0", label="deorbit time [days]"),
            Line2D([], [], color="C2", ls="dotted", label="m_c/M_s [%]"),
            Line2D([], [], color="C3", ls="dashed", label="cut probability [%]")]  # fmt: skip
    if target:
        keys.append(Line2D([], [], color="k", lw=2, label=f"target {100 * target:g} %"))
    if chosen:
        keys.append(Line2D([], [], color="k", marker="o", ls="none", label="chosen design"))
    ax.legend(handles=keys, fontsize=7, loc="upper right", framealpha=0.9)


LEGEND_WIDTHS = 12
"""Widths listed in a design figure's legend; more are read on a colour bar."""


def width_colours(widths_cm) -> list:
    """One distinct colour per width, in order along viridis (the default cycle's ten colours
    repeated from the eleventh width on: issue 42)."""
    import numpy as np
    from matplotlib import colormaps

    return list(colormaps["viridis"](np.linspace(0.0, 0.92, len(widths_cm))))


def _width_bar(fig, ax, widths_cm) -> None:
    """The widths' colour bar beside a figure of one curve per width."""
    import numpy as np
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    top = min(widths_cm) + (max(widths_cm) - min(widths_cm)) / 0.92  # the colours' 0–0.92 span
    bar = ScalarMappable(Normalize(min(widths_cm), top), colormaps["viridis"])
    fig.colorbar(bar, ax=ax, label="width w [cm]", boundaries=np.linspace(min(widths_cm),
                 max(widths_cm), 64))  # fmt: skip


def _paper_abscissa(ax, km_per_x: float) -> None:
    """The manual's abscissa L/h^{2/3} (Figs. 12–14) on the top axis, in 10⁶ m^{1/3}."""
    axis = ax.secondary_xaxis(
        "top", functions=(lambda km: km / km_per_x / 1e6, lambda x: x * 1e6 * km_per_x)
    )
    axis.set_xlabel(r"$L/h^{2/3}$ [10$^6$ m$^{1/3}$] (the manual's abscissa)", fontsize=8)


def plot_pareto(result, stem: Path) -> list[Path]:
    """The designs in the front's objectives (``optimum["pareto_objectives"]``), every pair's
    2-D projection: every design coloured by a design variable (the first design grid's field,
    else the varied tape dimension with most values) with its colour bar, the non-dominated
    ones ringed (the front in all objectives, so a projection shows some above its own 2-D
    front) and the Π optimum's design."""
    import itertools
    import math

    import numpy as np

    from baretether.design.pareto import DEFAULT_OBJECTIVES, OBJECTIVES

    t, opt = result.table, result.optimum
    names = opt.get("pareto_objectives") or list(DEFAULT_OBJECTIVES)
    pairs = list(itertools.combinations(names, 2))[:6]
    front = np.asarray(t["pareto"], dtype=bool)
    cols = min(3, len(pairs))
    rows = math.ceil(len(pairs) / cols)
    fig, axes = _subplots(rows, cols, figsize=(4.4 * cols + 1.2, 4.0 * rows), squeeze=False)
    colour_key, colour_label = _colour_variable(result)
    colour = np.asarray(t[colour_key], dtype=float)
    design = opt.get("design", {})
    points = None
    for ax, (a, b) in zip(axes.ravel(), pairs, strict=False):
        x, y = OBJECTIVES[a], OBJECTIVES[b]
        xs, ys = x.scale * np.asarray(t[x.column]), y.scale * np.asarray(t[y.column])
        points = ax.scatter(xs, ys, s=8, c=colour, cmap="viridis", label="designs")
        ax.scatter(xs[front], ys[front], s=30, facecolors="none", edgecolors="C3",
                   linewidths=1.0, label="Pareto front")  # fmt: skip
        if x.column in design and y.column in design:
            ax.plot([x.scale * design[x.column]], [y.scale * design[y.column]], "k*", ms=12,
                    label="Π optimum")  # fmt: skip
        ax.set_xscale("log" if x.log and np.all(xs[np.isfinite(xs)] > 0) else "linear")
        ax.set_yscale("log" if y.log and np.all(ys[np.isfinite(ys)] > 0) else "linear")
        ax.set_xlabel(x.label)
        ax.set_ylabel(y.label)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.ravel()[len(pairs) :]:
        ax.set_visible(False)
    axes.ravel()[0].legend(fontsize=8, loc="best")
    if points is not None:
        fig.colorbar(points, ax=list(axes.ravel()[: len(pairs)]), label=colour_label)
    fig.suptitle(f"{int(front.sum())} non-dominated of {front.size} designs in "
                 + ", ".join(names))  # fmt: skip
    return _save(fig, stem)


def plot_drag_fit(fit: DragFit, path: Path) -> Path:
    """The drag fit (:class:`baretether.studies.drag_fit.DragFit`) on two panels: above, the
    element sets' mean altitude (kept and left out), each arc's fitted decay and the
    predicted natural decay from the last set with its 90 % re-entry window; below, each arc's
    C_D·A/M against the prediction's with its 90 % band. ``path``: a PNG file."""
    import io
    from datetime import datetime, timedelta

    import numpy as np

    fig, (top, bottom) = _subplots(2, 1, figsize=(8.0, 7.0), sharex=True)
    for k, arc in enumerate(fit.arcs):
        when = [arc.start + timedelta(days=d) for d, _ in arc.model_track]
        top.plot(when, [h for _, h in arc.model_track], "C0-", lw=1.0,
                 label="fitted decay of each arc" if k == 0 else None)  # fmt: skip
        top.plot([arc.start, arc.end], [arc.start_altitude_km, arc.end_altitude_km], "ko", ms=4,
                 label="element sets (mean altitude)" if k == 0 else None)  # fmt: skip
    left_out = [datetime.fromisoformat(note.split(": ")[0] + ":00") for note in fit.outliers]
    for k, moment in enumerate(left_out):
        top.axvline(moment, color="C3", ls=":", lw=1.0,
                    label="element set left out" if k == 0 else None)  # fmt: skip
    p = fit.predicted_reentry
    last = fit.arcs[-1].end
    if p.get("track"):
        track = np.asarray(p["track"], dtype=float)
        top.plot([last + timedelta(days=float(d)) for d in track[:, 0]], track[:, 1], "C1--",
                 lw=1.5, label="predicted natural decay")  # fmt: skip
    if p.get("reentry_date_interval") and all(p["reentry_date_interval"]):
        low, high = (datetime.fromisoformat(x) for x in p["reentry_date_interval"])
        top.axvspan(low, high, color="C1", alpha=0.2, label="90 % re-entry window")
    top.set_ylabel("mean altitude a − R_E [km]")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="lower left")
    for k, arc in enumerate(fit.arcs):
        bottom.plot([arc.start, arc.end], [arc.coefficient_m2_kg] * 2, "C0-", lw=2.0,
                    label="each arc's C_D·A/M" if k == 0 else None)  # fmt: skip
    b = fit.ballistic_coefficient_m2_kg
    band = math.exp(fit.interval_z * fit.sigma_log)
    end = last + timedelta(days=float(p.get("reentry_time_days") or 30.0))
    bottom.fill_between([last, end], [b / band] * 2, [b * band] * 2, color="C1", alpha=0.25,
                        label="prediction's C_D·A/M, 90 %")  # fmt: skip
    bottom.plot([last, end], [b, b], "C1-", lw=2.0)
    bottom.set_ylabel("C_D·A/M [m²/kg]")
    bottom.set_xlabel("date (UTC)")
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=8, loc="best")
    fig.suptitle(f"drag fit of object {fit.catalogue_number}: {fit.epochs} element sets")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    return write_bytes_atomic(path, buffer.getvalue())


def _colour_variable(result) -> tuple[str, str]:
    """The column the Pareto figure colours by, and its label: the first design grid's
    field, else the tape dimension with most distinct values."""
    import numpy as np

    fields = list(result.optimum.get("design_fields", {}))
    if fields:
        return fields[0], fields[0]
    t = result.table
    units = {"length_km": "length [km]", "width_cm": "width [cm]", "thickness_um": "thickness [µm]"}
    key = max(units, key=lambda k: np.unique(t[k]).size)
    return key, units[key]


PLOT_TYPES = (
    "elements", "orbit", "environment", "electrical", "power", "mass", "stability", "libration",
)  # fmt: skip
"""The manual's six diagnostic types (§0.6.2.2 item 7(d)), the circuit's electrical power and
the rigid tether's libration (models.attitude = 'rigid')."""
LIBRATION_COLUMNS = tuple(n for n in FIGURE_PANELS["libration"] if n != "contactor_closed")
"""The rigid tether's own columns (a history with them draws ``libration``)."""


NATURAL_PLOT_TYPES = ("elements", "orbit", "environment")
"""What a natural decay draws: no tape flies, so its current, power, masses and Γ are not the
run's."""


def plot_types_of(history: dict, summary: dict | None = None) -> tuple[str, ...]:
    """The plot types a run's history has columns for (``libration``: a rigid tether's); a
    natural decay's (its ``summary`` says so) only :data:`NATURAL_PLOT_TYPES`."""
    if summary is not None and summary.get("run") == "natural decay":
        return NATURAL_PLOT_TYPES
    rigid = all(name in history for name in LIBRATION_COLUMNS)
    return tuple(k for k in PLOT_TYPES if k != "libration" or rigid)


PANELS = {kind: panels(kind) for kind in FIGURE_PANELS}
"""(column, label, scale) of each diagnostic figure's panels: the column schema's
(:mod:`baretether.mission.columns`)."""


GROWTH_RATE_NOTE = (
    "eq. 64: |Γ| indicates the growth rate; its sign is\n"
    "that of ε_i³ cos i, not a damping (any current\n"
    "destabilizes the vertical: manual §0.4.5)"
)
"""The stability figure's note on Γ (issue 42: a Γ ≤ 0 curve was read as "stable")."""

ANGLE_COLUMNS = ("raan_deg", "arg_perigee_deg")
"""Angles drawn without their 0/360° jumps."""


def continuous_degrees(angles_deg):
    """An angle history [deg] without the jumps of its 0/360° wrap: unwrapped, then shifted by
    whole turns so that its median lies in [0°, 360°) (Ω near 0 shows as −0.1 … 0.1, not as
    spikes to 360). NaN (an undefined angle: :func:`drawn_angle`) stays NaN, and the values on
    either side of it are unwrapped as one history."""
    import numpy as np

    angles = np.asarray(angles_deg, dtype=float)
    out = np.full(angles.shape, np.nan)
    defined = np.isfinite(angles)
    if not defined.any():
        return out
    unwrapped = np.degrees(np.unwrap(np.radians(angles[defined])))
    out[defined] = unwrapped - 360.0 * np.floor(np.median(unwrapped) / 360.0)
    return out


def drawn_angle(history: dict, name: str, angles_deg):
    """An angle column as a figure draws it: the argument of perigee only where it is defined
    (NaN where the eccentricity is below
    :data:`baretether.mission.summary.OMEGA_MIN_ECCENTRICITY`: on a near-circular orbit ω is
    the direction of a perigee that J2's short-period terms move at will, and unwrapping its
    noise drew a 700 km circular orbit's ω from −400 000° to +400 000°, issue 42), without its
    wrap jumps (:func:`continuous_degrees`). The node is drawn everywhere (undefined only at
    i = 0, which no tether mission flies)."""
    import numpy as np

    from baretether.mission.summary import OMEGA_MIN_ECCENTRICITY

    angles = np.asarray(angles_deg, dtype=float)
    if name == "arg_perigee_deg" and "eccentricity" in history:
        e = np.asarray(history["eccentricity"], dtype=float)
        angles = np.where(e >= OMEGA_MIN_ECCENTRICITY, angles, np.nan)
    return continuous_degrees(angles)


def plot_runs(runs: list[tuple[str, dict, dict]], kind: str, stem: Path) -> list[Path]:
    """:func:`runs_figure`, written as ``stem``.png and .svg."""
    return _save(runs_figure(runs, kind), stem)


_PENDING: tuple[list, list[tuple[str, Path]]] = ([], [])
"""The figures a forked worker of :func:`plot_many` draws (inherited, not pickled)."""


def _draw_pending(k: int) -> list[Path]:
    runs, jobs = _PENDING
    kind, stem = jobs[k]
    return plot_runs(runs, kind, stem)


def plot_many(runs: list[tuple[str, dict, dict]], jobs: list[tuple[str, Path]]) -> list[Path]:
    """:func:`plot_runs` for each (kind, stem) of ``jobs``, each figure written as soon as it is
    drawn. Where the process can fork safely (Linux, no other thread running: not inside the
    web server or under a live progress bar) the figures are drawn by forked workers, one per
    core: matplotlib renders on one core, and a run's seven figures took ~4 s one after the
    other."""
    import multiprocessing
    import os
    import sys
    import threading

    global _PENDING
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1
    workers = min(cores, len(jobs))
    if workers < 2 or sys.platform != "linux" or threading.active_count() > 1:
        return [p for kind, stem in jobs for p in plot_runs(runs, kind, stem)]
    _PENDING = (runs, jobs)
    try:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            drawn = pool.map(_draw_pending, range(len(jobs)), chunksize=1)
    finally:
        _PENDING = ([], [])
    return [p for paths in drawn for p in paths]


def runs_figure(runs: list[tuple[str, dict, dict]], kind: str):  # noqa: C901 (panel loop)
    """One diagnostic figure (a matplotlib Figure) for one or several runs overlaid. ``runs``
    holds (label, history columns, summary) for each run; x axis in days."""
    import numpy as np

    if kind not in PLOT_TYPES:
        raise ValueError(f"plot type {kind!r}: must be one of {', '.join(PLOT_TYPES)}")
    if kind == "mass":
        return _masses_figure(runs)
    if kind == "orbit":
        return _orbit_figure(runs)
    if kind == "libration":
        return _libration_figure(runs)
    panels = PANELS[kind]
    cols = 3 if len(panels) > 4 else 2
    rows = -(-len(panels) // cols)
    fig, axes = _subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    dense = False
    for ax, (name, label, scale) in zip(axes.flat, panels, strict=False):
        for k, (run_label, h, _) in enumerate(runs):
            if name not in h:
                continue
            y = h[name] * scale
            if name in ANGLE_COLUMNS:
                y = drawn_angle(h, name, y)
            days = h["time_days"]
            color = f"C{k}"
            if days.size > 20 * max(days[-1], 1.0):
                # a propagated history oscillates within each orbit: its range along the orbit
                # faintly (the envelope at the figure's resolution, extrema kept), and its daily
                # mean (and maximum, for the peak quantities) on top
                x, lo, hi = envelope(days, y)
                ax.fill_between(
                    x, lo, hi, lw=0, alpha=0.25, color=color, label=f"{run_label} along orbit"
                )
                dense = True
                day, mean, peak = daily_mean_and_max(days, y)
                ax.plot(day, mean, lw=1.4, color=color, label=f"{run_label} daily mean")
                if name in ("I_max_A", "V_max_V"):
                    ax.plot(day, peak, lw=0.9, ls="--", color=color, label=f"{run_label} max")
            else:
                ax.plot(days, y, lw=1.2, color=color, label=run_label)
        ax.set_xlabel("time [days]")
        ax.set_ylabel(label)
        if name == "arg_perigee_deg" and any(
            name in h and not np.isfinite(drawn_angle(h, name, h[name])).all() for _, h, _ in runs
        ):  # say why the panel has gaps, or is empty
            ax.text(0.02, 0.95, "ω drawn where e ≥ 0.001 (undefined on a circular orbit)",
                    transform=ax.transAxes, fontsize=7, va="top")  # fmt: skip
        if name == "orbit_mean_growth_rate_1_s":  # what Γ's sign is, and is not
            ax.text(0.02, 0.95, GROWTH_RATE_NOTE, transform=ax.transAxes, fontsize=6.5,
                    va="top")  # fmt: skip
        if name in LOG_COLUMNS and any(np.any(h.get(name, np.zeros(1)) > 0) for _, h, _ in runs):
            ax.set_yscale("log")
        elif name == "air_density_kg_m3":
            ax.text(0.5, 0.5, "air drag off", transform=ax.transAxes, ha="center", color="0.5")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(panels) :]:
        ax.set_visible(False)
    # a legend wherever a panel shows more than one kind of line (runs, or the band, daily
    # mean and maximum of a propagated history)
    for ax in list(axes.flat)[: len(panels)]:
        if (len(runs) > 1 or dense) and len(ax.get_legend_handles_labels()[0]) > 1:
            ax.legend(fontsize=7)
    fig.suptitle(
        {
            "elements": "Orbital elements",
            "environment": "Environment along the orbit",
            "electrical": "Tether electrical quantities",
            "power": "Electrical power of the circuit",
            "stability": "Dynamic stability indicators",
        }[kind]
    )
    return fig


def _libration_figure(runs):
    """The rigid tether's angles and libration energy against time, and its portrait (out-of-
    plane against in-plane angle); the horizontal (|θ| = 90°, the tumble) marked."""
    import numpy as np

    fig, axes = _subplots(2, 2, figsize=(11, 7.0))
    (ax_in, ax_port), (ax_out, ax_energy) = axes
    for k, (label, h, summary) in enumerate(runs):
        if not all(name in h for name in LIBRATION_COLUMNS):
            continue
        days = h["time_days"]
        stride = max(1, days.size // 20000)  # the figure's resolution: no more points than that
        color = f"C{k}"
        attitude = summary.get("attitude") or {}
        tumble = attitude.get("tumble_time_days")
        control = attitude.get("control", "none")
        tag = label if control == "none" else f"{label}, {control} control"
        tag += f" (tumbled at day {tumble:.1f})" if tumble is not None else ""
        theta = np.array(h["inplane_angle_deg"][::stride], dtype=float)
        theta[1:][np.abs(np.diff(theta)) > 180.0] = np.nan  # no line across the ±180° wrap
        phi = h["outofplane_angle_deg"][::stride]
        energy = h["libration_energy_J"][::stride]
        ax_in.plot(days[::stride], theta, lw=0.5, color=color, label=tag)
        ax_out.plot(days[::stride], phi, lw=0.5, color=color, label=tag)
        floor = 1e-6 * max(float(np.max(energy)), 1e-300)
        ax_energy.semilogy(
            days[::stride], np.maximum(energy, floor), lw=0.5, color=color, label=tag
        )
        ax_port.plot(theta, phi, lw=0.3, color=color, label=tag)
    for ax in (ax_in, ax_port):
        for edge in (-90.0, 90.0):
            (ax.axhline if ax is ax_in else ax.axvline)(edge, color="0.4", ls=":", lw=1)
    ax_in.set_ylabel("in-plane angle θ [deg]")
    ax_out.set_ylabel("out-of-plane angle φ [deg]")
    ax_energy.set_ylabel("libration energy [J]")
    for ax in (ax_in, ax_out, ax_energy):
        ax.set_xlabel("time [days]")
    ax_port.set_xlabel("in-plane angle θ [deg] (±90°: horizontal)")
    ax_port.set_ylabel("out-of-plane angle φ [deg]")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle("Tether libration (rigid rod)")
    return fig


ENVELOPE_BINS = 600
"""Columns of a figure's envelope: about one per pixel of a 4-inch panel at 110 dpi and more."""


def envelope(x, y, bins: int = ENVELOPE_BINS):
    """(x, min, max) of y over ``bins`` equal spans of the sorted x: a dense history drawn at
    the figure's resolution, its extrema kept (drawing every point of a 36 000-row history
    cost seconds a figure, most of it in the SVG)."""
    import numpy as np

    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size <= 2 * bins:
        return x, y, y
    edges = np.linspace(x[0], x[-1], bins + 1)
    starts = np.unique(np.searchsorted(x, edges[:-1], side="left"))
    starts = starts[starts < x.size]
    lo = np.fmin.reduceat(y, starts)
    hi = np.fmax.reduceat(y, starts)
    ends = np.append(starts[1:], x.size) - 1
    return 0.5 * (x[starts] + x[ends]), lo, hi


def daily_mean_and_max(days, y):
    """Daily means and maxima of a history column (a day holding a NaN has a NaN mean)."""
    import numpy as np

    bins = np.floor(days).astype(int)
    keys, index = np.unique(bins, return_inverse=True)
    mean = np.bincount(index, weights=y) / np.bincount(index)
    peak = np.full(keys.size, -np.inf)
    np.fmax.at(peak, index, y)  # NaN (an undefined angle) skipped
    peak[np.isneginf(peak)] = np.nan
    return keys + 0.5, mean, peak


def _orbit_figure(runs):
    fig, (ax1, ax2) = _subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.6, 1]})
    import numpy as np

    for k, (label, h, _) in enumerate(runs):
        color = f"C{k}"
        if "latitude_deg" in h:
            first = h["time_days"] <= 1.0
            lon = h["longitude_deg"][first].copy()
            lat = h["latitude_deg"][first]
            lon[1:][np.abs(np.diff(lon)) > 180.0] = np.nan  # no lines across the date line
            ax1.plot(lon, lat, lw=0.8, color=color, label=label)
        mean = "altitude_km" not in h  # the averaged model's: the mean orbit's a − R_E
        ax2.plot(
            h["time_days"],
            h["mean_altitude_km" if mean else "altitude_km"],
            lw=0.3,
            alpha=0.35,
            color=color,
            label=f"{label} {'mean altitude' if mean else 'altitude'}",
        )
        ax2.plot(
            h["time_days"], h["perigee_altitude_km"], lw=1.2, color=color, label=f"{label} perigee"
        )
    ax1.set_xlim(-180, 180)
    ax1.set_ylim(-90, 90)
    ax1.set_xlabel("longitude [deg]")
    ax1.set_ylabel("latitude [deg]")
    ax1.set_title(
        "ground track, first day"
        + (
            ""
            if any("latitude_deg" in h for _, h, _ in runs)
            else " (not kept by the circular model)"
        )
    )
    ax1.grid(True, alpha=0.3)
    ax2.set_xlabel("time [days]")
    ax2.set_ylabel("altitude [km]")
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7)
    return fig


def _masses_figure(runs):
    import numpy as np

    keys = [(key, label.replace(" ", "\n")) for key, label in MASS_BARS]
    fig, ax = _subplots(figsize=(7.5, 4.2))
    width = 0.8 / max(len(runs), 1)
    x = np.arange(len(keys))
    for k, (label, _, summary) in enumerate(runs):
        masses = summary.get("masses", {})
        values = [masses.get(key, 0.0) for key, _ in keys]
        bars = ax.bar(x + k * width - 0.4 + width / 2, values, width, label=label)
        for bar, value in zip(bars, values, strict=True):
            ax.annotate(
                f"{value:.2f}",
                (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                ha="center",
                va="bottom",
                fontsize=8,
            )
    ax.set_xticks(x, [name for _, name in keys])
    ax.set_ylabel("mass [kg]")
    ax.set_title("Tether system masses")
    ax.grid(True, axis="y", alpha=0.3)
    if len(runs) > 1:
        ax.legend(fontsize=8)
    return fig


def reentry_cdf_figure(rows: list[dict]) -> Figure:
    """The compliance study's figure: the fraction of samples re-entered by each time, tethered
    and natural (samples that did not re-enter within the run never reach the curve), with the
    5- and 25-year rules and the 0.9 probability line."""
    import numpy as np

    from baretether.mission.lifetime import end_years

    fig, ax = _subplots(figsize=(7.5, 4.4))
    n = len(rows)
    for prefix, label, colour in (
        ("", "with the tether", "C0"),
        ("natural_", "natural decay", "C3"),
    ):
        years = np.sort(end_years(rows, prefix))
        years = years[np.isfinite(years)]
        share = np.arange(1, years.size + 1) / n
        ax.step(
            np.concatenate([[0.0], years]),
            np.concatenate([[0.0], share]),
            where="post",
            color=colour,
            label=f"{label} ({100 * years.size / n:.0f} % re-entered)",
        )
    for rule, style in ((5.0, "--"), (25.0, ":")):
        ax.axvline(rule, color="0.3", linestyle=style, label=f"{rule:g}-year rule")
    ax.axhline(0.9, color="C2", linewidth=0.8, label="probability 0.9")
    ax.set_xscale("log")
    ax.set_xlim(left=min(0.05, ax.get_xlim()[0]))
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel("time to re-entry [years]")
    ax.set_ylabel("fraction of samples re-entered")
    ax.set_title(f"Compliance study: {n} samples")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return fig


def histograms_figure(rows: list[dict], keys: list[str]) -> Figure:
    """Every batch's: histograms of the time to the final altitude and the cut probability (to
    the final altitude; a compliance sample's to re-entry)."""
    import numpy as np

    t = np.array([r["deorbit_time_days"] for r in rows])
    key = "cut_probability" if "cut_probability" in rows[0] else "cut_probability_to_reentry"
    nc = np.array([100 * r[key] for r in rows])
    fig, (a1, a2) = _subplots(1, 2, figsize=(10, 3.8))
    bins = min(30, max(5, len(rows) // 3))
    a1.hist(t, bins=bins, color="C0", label="to the final altitude")
    a1.set_xlabel("deorbit time to the final altitude [days]")
    a2.hist(nc, bins=bins, color="C3", label="cut probability")
    a2.set_xlabel(
        "cut probability to re-entry [%]" if key.endswith("reentry") else "cut probability [%]"
    )
    for ax in (a1, a2):
        ax.set_ylabel("cases")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right")
    fig.suptitle(f"{len(rows)} cases")
    return fig


def scan_curve_figure(rows: list[dict], keys: list[str]) -> Figure | None:
    """A scan over one key: the deorbit time and the cut probability against it."""
    import numpy as np

    if len(keys) != 1:
        return None
    t = np.array([r["deorbit_time_days"] for r in rows])
    nc = np.array([100 * r["cut_probability"] for r in rows])
    x = np.array([r[keys[0]] for r in rows], dtype=float)
    order = np.argsort(x)
    fig, ax1 = _subplots(figsize=(6.5, 4.0))
    (time_line,) = ax1.plot(
        x[order], t[order], "o-", color="C0", label="deorbit time (to the final altitude)"
    )
    ax1.set_xlabel(keys[0])
    ax1.set_ylabel("time to the final altitude [days]", color="C0")
    ax2 = ax1.twinx()
    (cut_line,) = ax2.plot(x[order], nc[order], "s--", color="C3", label="cut probability")
    ax2.set_ylabel("cut probability [%]", color="C3")
    ax1.grid(True, alpha=0.3)
    ax1.legend(handles=[time_line, cut_line], loc="best")
    ax1.set_title(f"Scan over {keys[0]}")
    return fig


def scan_map_figure(rows: list[dict], keys: list[str]) -> Figure | None:
    """A scan over two keys: a map of the deorbit time."""
    import numpy as np

    if len(keys) != 2:
        return None
    xs = np.unique([r[keys[0]] for r in rows])
    ys = np.unique([r[keys[1]] for r in rows])
    grid = np.full((ys.size, xs.size), np.nan)
    for r in rows:
        grid[np.searchsorted(ys, r[keys[1]]), np.searchsorted(xs, r[keys[0]])] = r[
            "deorbit_time_days"
        ]
    fig, ax = _subplots(figsize=(6.5, 4.8))
    mesh = ax.pcolormesh(xs, ys, grid, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="deorbit time [days]")
    ax.set_xlabel(keys[0])
    ax.set_ylabel(keys[1])
    ax.set_title(f"Deorbit time over {keys[0]} × {keys[1]}")
    return fig


BATCH_FIGURES: dict[str, Callable[[list[dict], list[str]], Figure | None]] = {
    "histograms": histograms_figure,
    "scan_curve": scan_curve_figure,
    "scan_map": scan_map_figure,
    "reentry_cdf": lambda rows, keys: reentry_cdf_figure(rows),
}
"""A study's figures by name (a study lists the ones it draws, :attr:`Study.figures`): each
from the batch's rows and its table's input keys (None: not for these keys)."""


def batch_figures(rows: list[dict], keys: list[str], study: Study) -> dict[str, Figure]:
    """The ``study``'s figures of a batch (matplotlib Figures, in its order of preference) that
    its rows and keys make: :data:`BATCH_FIGURES`."""
    figures = {name: BATCH_FIGURES[name](rows, keys) for name in study.figures}
    return {name: fig for name, fig in figures.items() if fig is not None}


def plot_batch(rows: list[dict], keys: list[str], folder: Path, study: Study) -> list[Path]:
    """:func:`batch_figures`, written into ``folder`` as PNG and SVG."""
    paths: list[Path] = []
    for name, fig in batch_figures(rows, keys, study).items():
        paths += _save(fig, folder / name)
    return paths
