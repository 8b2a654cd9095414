"""Plotly figure specifications (plain JSON, drawn by the page's local plotly.min.js) of a run.

The manual's six diagnostic types and the rigid tether's libration, and the optimization's design
figures (Figs. 12–14 and the Pareto front). Propagated
histories (many points per orbit) are reduced to daily means (and maxima for the peak current
and voltage), which is what a reader can see at this scale.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from baretether.io.plots import (
    ANGLE_COLUMNS,
    PANELS,
    PLOT_TYPES,
    daily_mean_and_max,
    drawn_angle,
)
from baretether.io.results import read_history
from baretether.physics.masses import MASS_BARS

DESIGN_TYPES = ("design-pi", "design-mass-time", "design-diagram", "design-pareto")


def _series(h: dict, name: str, scale: float) -> list[dict]:
    days = h["time_days"]
    y = h[name] * scale
    if name in ANGLE_COLUMNS:
        y = drawn_angle(h, name, y)
    if days.size > 20 * max(days[-1], 1.0):
        day, mean, peak = daily_mean_and_max(days, y)
        traces = [{"x": day.tolist(), "y": mean.tolist(), "name": "daily mean", "mode": "lines"}]
        if name in ("I_max_A", "V_max_V"):
            traces.append(
                {
                    "x": day.tolist(),
                    "y": peak.tolist(),
                    "name": "daily max",
                    "mode": "lines",
                    "line": {"dash": "dash"},
                }
            )
        return traces
    return [{"x": days.tolist(), "y": y.tolist(), "name": name, "mode": "lines"}]


def fitted_range(values: list[float]) -> list[float] | None:
    """A y-axis range that fits the data: its span and 5 % either side; a (nearly) constant
    series gets ±0.1 % of its value (Plotly's own choice for one is the value ± 1: an
    eccentricity of 0.005 drawn on −1…1), a series of zeros ±1. None (Plotly's autorange)
    without finite data."""
    y = np.asarray(values, dtype=float)
    y = y[np.isfinite(y)]
    if y.size == 0:
        return None
    lo, hi = float(y.min()), float(y.max())
    pad = max(0.05 * (hi - lo), 1e-3 * max(abs(lo), abs(hi)))
    return [lo - pad, hi + pad] if pad > 0 else [lo - 1.0, hi + 1.0]  # zero throughout


def figure(folder: Path, kind: str) -> dict:
    """{"data": [...], "layout": {...}} for one plot type of a run folder."""
    if kind in DESIGN_TYPES:
        return _design(folder, kind)
    if kind not in PLOT_TYPES:
        raise ValueError(f"plot type {kind!r}: one of {', '.join(PLOT_TYPES + DESIGN_TYPES)}")
    if not (folder / "history.csv").exists():
        raise ValueError(f"{folder.name} has no history")
    h = read_history(folder)
    if kind == "mass":
        masses = json.loads((folder / "summary.json").read_text()).get("masses", {})
        keys = [key for key, _ in MASS_BARS]
        return {
            "data": [
                {
                    "type": "bar",
                    "x": [label for _, label in MASS_BARS],
                    "y": [masses.get(k, 0.0) for k in keys],
                    "text": [f"{masses.get(k, 0.0):.2f}" for k in keys],
                    "textposition": "outside",
                }
            ],
            "layout": {
                "title": {"text": "Tether system masses"},
                "yaxis": {"title": {"text": "mass [kg]"}},
            },
        }
    if kind == "orbit":
        data = [
            {
                "x": h["time_days"][:: max(1, h["time_days"].size // 3000)].tolist(),
                "y": h["perigee_altitude_km"][:: max(1, h["time_days"].size // 3000)].tolist(),
                "name": "perigee altitude",
                "mode": "lines",
            }
        ]
        return {
            "data": data,
            "layout": {
                "title": {"text": "Orbit decay"},
                "xaxis": {"title": {"text": "days"}},
                "yaxis": {"title": {"text": "perigee altitude [km]"}},
            },
        }
    panels = [p for p in PANELS[kind] if p[0] in h]
    data, layout = [], {"title": {"text": kind}, "showlegend": False, "height": 260 * len(panels)}
    for k, (name, label, scale) in enumerate(panels, start=1):
        traces = _series(h, name, scale)
        for trace in traces:
            trace.update(xaxis=f"x{k}", yaxis=f"y{k}")
            data.append(trace)
        step = 1.0 / len(panels)
        layout[f"yaxis{k}"] = {
            "title": {"text": label},
            "domain": [1 - k * step + 0.04, 1 - (k - 1) * step],
            "anchor": f"x{k}",
            "range": fitted_range([y for t in traces for y in t["y"]]),
        }
        layout[f"xaxis{k}"] = {
            "title": {"text": "days" if k == len(panels) else ""},
            "anchor": f"y{k}",
        }
    return {"data": data, "layout": layout}


def _design(folder: Path, kind: str) -> dict:
    if not (folder / "designs.csv").exists():
        raise ValueError(f"{folder.name} is not an optimization run")
    t = read_history(folder, "designs.csv")
    optimum = json.loads((folder / "optimum.json").read_text())
    if kind == "design-pareto":
        return _pareto(t, optimum)
    # the optimum's point of the design grids (circuit fields), when there are any
    chosen = np.ones(t["Pi"].size, dtype=bool)
    for name, value in optimum.get("design_fields", {}).items():
        chosen &= t[name] == value
    h_um = optimum.get("thickness_um")
    if h_um is not None and np.any(t["thickness_um"] == h_um):
        chosen &= t["thickness_um"] == h_um
    t = {k: v[chosen] for k, v in t.items()}
    if kind in ("design-pi", "design-mass-time"):
        return _pi_curves(t, optimum, "Pi" if kind == "design-pi" else "mass_ratio_x_time")
    return _design_diagram(t, optimum)


def _length_axis(t: dict, optimum: dict) -> tuple[float, str]:
    """(km per unit of L/h^(2/3), the axis title): the figures' abscissa is the tape's length
    in km at the optimum's thickness (the manual's L/h^(2/3) in the title), not m^(1/3) × 10⁶."""
    h_um = float(optimum.get("thickness_um", t["thickness_um"][0]))
    km_per_x = (h_um * 1e-6) ** (2.0 / 3.0) / 1e3
    return (
        km_per_x,
        f"tape length L [km] (h = {h_um:g} µm; L/h^(2/3) = L/{km_per_x * 1e6:.3g} ×10⁶)",
    )


def _pi_curves(t: dict, optimum: dict, key: str) -> dict:
    """Π (or m_c/M_s × t_d) against the tape's length, one curve per width, each its own colour
    (manual Figs. 12–13)."""
    from plotly.colors import sample_colorscale

    widths = np.unique(t["width_cm"])
    colours = sample_colorscale("Viridis", list(np.linspace(0.0, 0.92, len(widths))))
    km_per_x, title = _length_axis(t, optimum)
    data = []
    for w, colour in zip(widths, colours, strict=True):
        sel = t["width_cm"] == w
        data.append(
            {
                "x": (t["L_over_h23"][sel] * km_per_x).tolist(),
                "y": t[key][sel].tolist(),
                "name": f"w = {w:g} cm",
                "mode": "lines",
                "line": {"color": colour},
            }
        )
    x_opt = optimum.get("optimal_L_over_h23")
    l_opt = x_opt * km_per_x if x_opt else None
    layout = {
        "title": {"text": "Π = N_c m_c/M_s" if key == "Pi" else "m_c/M_s × t_d [days]"},
        "xaxis": {"title": {"text": title}},
        "yaxis": {"type": "log"},
        "shapes": [
            {
                "type": "line",
                "x0": l_opt,
                "x1": l_opt,
                "yref": "paper",
                "y0": 0,
                "y1": 1,
                "line": {"dash": "dash"},
            }
        ]
        if l_opt
        else [],
    }
    return {"data": data, "layout": layout}


def _design_diagram(t: dict, optimum: dict) -> dict:
    """log10 t_d and N_c over (the tape's length, width), and the chosen design (manual
    Fig. 14)."""
    xs, ws = np.unique(t["L_over_h23"]), np.unique(t["width_cm"])
    km_per_x, title = _length_axis(t, optimum)
    z = {
        k: [[float(t[k][(t["width_cm"] == w) & (t["L_over_h23"] == x)][0]) for x in xs] for w in ws]
        for k in ("deorbit_time_days", "cut_probability")
    }
    lengths = (xs * km_per_x).tolist()
    data = [
        {
            "type": "contour",
            "x": lengths,
            "y": ws.tolist(),
            "z": np.log10(z["deorbit_time_days"]).tolist(),
            "name": "log10 deorbit time [days]",
            "colorscale": "Blues",
            "contours": {"coloring": "lines", "showlabels": True},
        },
        {
            "type": "contour",
            "x": lengths,
            "y": ws.tolist(),
            "z": (100 * np.array(z["cut_probability"])).tolist(),
            "name": "cut probability [%]",
            "colorscale": "Reds",
            "contours": {
                "coloring": "lines",
                "showlabels": True,
                "start": 0.5,
                "end": 10,
                "size": 0.5,
            },
            "showscale": False,
        },
    ]
    if "width_cm" in optimum:
        data.append(
            {
                "x": [optimum["optimal_L_over_h23"] * km_per_x],
                "y": [optimum["width_cm"]],
                "mode": "markers",
                "name": "design",
                "marker": {"size": 10},
            }
        )
    return {
        "data": data,
        "layout": {
            "title": {"text": "Design diagram: log10 t_d (blue), cut probability % (red)"},
            "xaxis": {"title": {"text": title}},
            "yaxis": {"title": {"text": "width [cm]"}},
        },
    }


def _pareto(t: dict, optimum: dict) -> dict:
    """The designs in the front's objectives (the first three pairs of
    ``optimum["pareto_objectives"]``), the non-dominated designs marked, the Π optimum's design
    (io.plots.plot_pareto's figure)."""
    import itertools

    from baretether.design.pareto import DEFAULT_OBJECTIVES, OBJECTIVES

    front = t["pareto"] > 0.5 if "pareto" in t else np.zeros(t["Pi"].size, dtype=bool)
    design = optimum.get("design", {})
    data: list[dict] = []
    layout: dict = {"title": {"text": f"{int(front.sum())} non-dominated of {front.size} designs"},
                    "height": 420, "legend": {"orientation": "h"}}  # fmt: skip
    names = optimum.get("pareto_objectives") or list(DEFAULT_OBJECTIVES)
    pairs = list(itertools.combinations(names, 2))[:3]
    for k, (a, b) in enumerate(pairs, start=1):
        ox, oy = OBJECTIVES[a], OBJECTIVES[b]
        (kx, sx, lx), (ky, sy, ly) = ((o.column, o.scale, o.label) for o in (ox, oy))
        axes = {"xaxis": f"x{k}", "yaxis": f"y{k}", "showlegend": k == 1}
        data.append(
            {
                "x": (sx * t[kx]).tolist(),
                "y": (sy * t[ky]).tolist(),
                "mode": "markers",
                "name": "designs",
                "marker": {"color": "#bbb", "size": 4},
                **axes,
            }
        )
        data.append(
            {
                "x": (sx * t[kx][front]).tolist(),
                "y": (sy * t[ky][front]).tolist(),
                "mode": "markers",
                "name": "Pareto front",
                "marker": {"color": "#d62728", "size": 6},
                **axes,
            }
        )
        if kx in design and ky in design:
            data.append(
                {
                    "x": [sx * design[kx]],
                    "y": [sy * design[ky]],
                    "mode": "markers",
                    "name": "Π optimum",
                    "marker": {"color": "black", "size": 12, "symbol": "star"},
                    **axes,
                }
            )
        layout[f"xaxis{k}"] = {
            "title": {"text": lx},
            "type": "log" if ox.log else "linear",
            "domain": [(k - 1) / 3 + 0.03, k / 3 - 0.03],
            "anchor": f"y{k}",
        }
        layout[f"yaxis{k}"] = {
            "title": {"text": ly},
            "type": "log" if oy.log else "linear",
            "anchor": f"x{k}",
        }
    return {"data": data, "layout": layout}  # fmt: skip
