"""The report's figures, drawn with matplotlib (Agg back-end) and saved as PNG and SVG.

Each `fig_*` function returns a Figure record (file stem, title, caption) or None when its data
is absent, so callers can try every figure on every folder.
"""
import collections
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the back-end is chosen)
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

import rundata  # noqa: E402

PNG_DPI = 110
# Deterministic SVG ids, and no creation date in either file: the same run gives the same report.
plt.rcParams.update({"svg.hashsalt": "stride-report", "font.size": 9, "axes.grid": True,
                     "grid.alpha": 0.3, "legend.fontsize": 8, "legend.framealpha": 0.85})
SVG_METADATA = {"Date": None}
PNG_METADATA = {"Software": "stride report (matplotlib)"}
OUTPUT_UNITS = {"com_z": "m", "swing_x": "m", "swing_z": "m", "pitch": "rad"}
OUTPUT_TITLES = {"com_z": "COM height", "swing_x": "swing foot x", "swing_z": "swing foot z",
                 "pitch": "pelvis pitch"}
STANCE_LEFT = 1  # Side::kLeft
STANCE_SHADE = "#d9d9d9"
TERRAIN_SHADES = ("#fff2cc", "#dae8fc", "#e1d5e7", "#d5e8d4", "#f8cecc", "#ffe6cc")
TERRAIN_LABEL_MIN_FRACTION = 0.04  # bands narrower than this share of the time axis go unnamed
LOG_AXIS_RATIO = 10.0
CLIP_PERCENTILE = 0.2  # velocity panels show the 0.2..99.8 percentile range while walking
SPEED_COLUMNS = ("controller.hlip.velocity_desired_mps", "velocity_desired_mps")
DEFAULT_WINDOW_S = 3.0
WINDOW_OFFSET_S = 2.0  # default window start after walking begins (past the start transient)

Figure = collections.namedtuple("Figure", "stem title caption")


def save(fig, out_dir, stem, title, caption):
    """Writes `stem`.png and `stem`.svg into out_dir, closes the figure, returns its record."""
    fig.savefig(os.path.join(out_dir, stem + ".png"), dpi=PNG_DPI, metadata=PNG_METADATA,
                bbox_inches="tight")
    fig.savefig(os.path.join(out_dir, stem + ".svg"), metadata=SVG_METADATA, bbox_inches="tight")
    plt.close(fig)
    return Figure(stem, title, caption)


def choose_window(cycles, start_s=None, length_s=DEFAULT_WINDOW_S):
    """(t0, t1) of the tracking window: by default WINDOW_OFFSET_S after walking starts, moved
    earlier (never before walking starts) so that it fits into the run."""
    t = cycles["time_s"]
    walk = rundata.walking_start(cycles)
    if start_s is None:
        start_s = max(walk, min(walk + WINDOW_OFFSET_S, float(t[-1]) - length_s))
    return start_s, min(start_s + length_s, float(t[-1]))


def window_mask(cycles, window):
    """Boolean mask of the rows inside window = (t0, t1)."""
    t = cycles["time_s"]
    return (t >= window[0]) & (t <= window[1])


def shade_stance(ax, t, stance):
    """Grey bands where the left leg is the stance leg (white: right stance)."""
    for t0, t1, side in rundata.constant_runs(t, stance):
        if side == STANCE_LEFT:
            ax.axvspan(t0, t1, color=STANCE_SHADE, alpha=0.6, lw=0, zorder=0)


def output_title(output):
    """An output's name in figures (the telemetry name for outputs this module does not know)."""
    return OUTPUT_TITLES.get(output, output.replace("_", " "))


def output_unit(output):
    """An output's unit ('–' when unknown)."""
    return OUTPUT_UNITS.get(output, "–")


def fig_output_tracking(run, out_dir, window):
    """Paper Fig. 5: desired vs actual task-space outputs over a time window, for every output
    the controller tracks (a y_des_/y_act_ pair: COM x, which the walkers do not track, has
    none)."""
    c = run.cycles
    outputs = [o for o in (c.outputs if c is not None else [])
               if c.has(f"y_des_{o}", f"y_act_{o}")]
    if not outputs or not c.has("time_s"):
        return None
    m = window_mask(c, window)
    if m.sum() < 2:
        return None
    t = c["time_s"][m]
    fig, axes = plt.subplots(len(outputs), 1, figsize=(7.5, 1.9 * len(outputs)), sharex=True,
                             squeeze=False)
    for ax, o in zip(axes[:, 0], outputs):
        if c.has("stance"):
            shade_stance(ax, t, c["stance"][m])
        ax.plot(t, c[f"y_des_{o}"][m], "--", color="C3", lw=1.2, label="desired")
        ax.plot(t, c[f"y_act_{o}"][m], "-", color="C0", lw=1.0, label="actual")
        ax.set_ylabel(f"{output_title(o)} ({output_unit(o)})")
    axes[0, 0].legend(loc="upper right", ncol=2)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].set_title(f"{run.title}: output tracking")
    fig.tight_layout()
    caption = (f"Output tracking of {run.title} (like the paper's Fig. 5), t = {window[0]:.2f}"
               f"–{window[1]:.2f} s: desired (dashed) and actual (solid) "
               + ", ".join(f"{output_title(o)} y_{o} ({output_unit(o)})" for o in outputs)
               + "; stance-foot-relative. Grey bands: left leg in stance; white: right leg.")
    return save(fig, out_dir, "fig5_output_tracking", "Output tracking, desired vs actual",
                caption)


def fig_joint_tracking(run, out_dir, window):
    """Desired vs measured joint angles of the four joints over the tracking window."""
    c = run.cycles
    joints = [j for j in rundata.JOINTS if c is not None and c.has(f"q_des_{j}_rad", f"q_{j}_rad")]
    if not joints or not c.has("time_s"):
        return None
    m = window_mask(c, window)
    if m.sum() < 2:
        return None
    t = c["time_s"][m]
    fig, axes = plt.subplots(2, 2, figsize=(8.5, 4.6), sharex=True, squeeze=False)
    for ax, j in zip(axes.flat, joints):
        if c.has("stance"):
            shade_stance(ax, t, c["stance"][m])
        ax.plot(t, c[f"q_des_{j}_rad"][m], "--", color="C3", lw=1.2, label="q_des")
        ax.plot(t, c[f"q_{j}_rad"][m], "-", color="C0", lw=1.0, label="q (encoder)")
        ax.set_title(j.replace("_", " "))
        ax.set_ylabel("angle (rad)")
    for ax in axes.flat[len(joints):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(loc="upper right", ncol=2)
    fig.suptitle(f"{run.title}: joint tracking")
    fig.tight_layout()
    caption = (f"Joint tracking of {run.title}, t = {window[0]:.2f}–{window[1]:.2f} s: commanded "
               "joint angle q_des (dashed) and the encoder's measured angle q (solid), in rad, for "
               + ", ".join(j.replace("_", " ") for j in joints)
               + ". Grey bands: left leg in stance.")
    return save(fig, out_dir, "fig5_joint_tracking", "Joint tracking, q_des vs q", caption)


def shade_terrain(ax, c):
    """Coloured bands per terrain block with its name at the top; True when drawn."""
    if not c.has(rundata.TERRAIN_COLUMN, "time_s"):
        return False
    runs = rundata.constant_runs(c["time_s"], c[rundata.TERRAIN_COLUMN])
    if len(runs) < 2:
        return False
    span = runs[-1][1] - runs[0][0]
    for t0, t1, block in runs:
        if block < 0:
            continue  # rigid floor or connector: left white
        ax.axvspan(t0, t1, color=TERRAIN_SHADES[int(block) % len(TERRAIN_SHADES)], lw=0, zorder=0)
        if t1 - t0 < TERRAIN_LABEL_MIN_FRACTION * span:
            continue  # too narrow to name without overlapping its neighbours
        ax.text((t0 + t1) / 2, 0.97, terrain_label(c, block), transform=ax.get_xaxis_transform(),
                ha="center", va="top", fontsize=7, clip_on=True)
    return True


def terrain_label(c, block):
    """The terrain material's name when known, else its index (-1: rigid floor)."""
    if block < 0:
        return "rigid floor"
    return c.terrain_names.get(int(block), f"terrain {int(block)}")


def robust_ylim(ax, c, keys):
    """Limits the y axis to the CLIP_PERCENTILE..(100 - CLIP_PERCENTILE) range of the columns
    after walking starts (plus a margin) when the full range would be much wider; True when it
    clipped."""
    walking = c["time_s"] >= rundata.walking_start(c)
    values = np.concatenate([c[k][walking] for k in keys])
    values = values[np.isfinite(values)]
    if values.size < 10:
        return False
    lo, hi = np.percentile(values, [CLIP_PERCENTILE, 100 - CLIP_PERCENTILE])
    margin = 0.15 * max(hi - lo, 1e-3)
    full_lo, full_hi = ax.get_ylim()
    if full_lo >= lo - 2 * margin and full_hi <= hi + 2 * margin:
        return False
    ax.set_ylim(lo - margin, hi + margin)
    return True


def fig_velocity(runs, out_dir):
    """Paper Fig. 6: COM and stance-foot horizontal velocity over time, one panel per run."""
    runs = [r for r in runs if r.cycles is not None and r.cycles.has("time_s", "com_xd_mps")]
    if not runs:
        return None
    fig, axes = plt.subplots(len(runs), 1, figsize=(8.5, 2.3 * len(runs) + 0.4), sharex=True,
                             squeeze=False)
    any_foot, any_terrain, clipped = False, False, False
    for ax, r in zip(axes[:, 0], runs):
        c = r.cycles
        t = c["time_s"]
        any_terrain |= shade_terrain(ax, c)
        ax.plot(t, c["com_xd_mps"], color="C0", lw=0.7, label="COM ẋ")
        if c.has("stance_foot_xd_mps"):
            any_foot = True
            ax.plot(t, c["stance_foot_xd_mps"], color="C1", lw=0.7, label="stance foot ẋ")
        if c.has("v_des_mps"):
            ax.plot(t, c["v_des_mps"], "--", color="k", lw=1.0, label="desired")
        clipped |= robust_ylim(ax, c, [k for k in ("com_xd_mps", "stance_foot_xd_mps", "v_des_mps")
                                       if c.has(k)])
        title = r.title
        if c.has(rundata.TERRAIN_COLUMN) and len(np.unique(c[rundata.TERRAIN_COLUMN])) == 1:
            title += f" ({terrain_label(c, c[rundata.TERRAIN_COLUMN][0])})"
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("velocity (m/s)")
        ax.legend(loc="lower right", ncol=3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    what = "COM horizontal velocity (blue)"
    what += " and stance-foot horizontal velocity (orange)" if any_foot else (
        " (this run has no stance_foot_xd_mps column, so no stance-foot velocity)")
    caption = (f"{what} over time in m/s, like the paper's Fig. 6; dashed: desired speed. "
               + ("One panel per scenario: " if len(runs) > 1 else "Scenario: ")
               + ", ".join(r.title for r in runs) + "."
               + (f" The velocity axis covers {100 - 2 * CLIP_PERCENTILE:g} % of the samples "
                  "after walking starts; rarer spikes (impacts, the release) run off it."
                  if clipped else "")
               + (" Coloured bands: time over terrain blocks (material under the stance foot);"
                  " white: rigid floor and connectors." if any_terrain else ""))
    return save(fig, out_dir, "fig6_velocity", "COM and stance-foot horizontal velocity", caption)


def push_caption(runs):
    """Sentence(s) quoting each run's push metrics from summary.json, or ''."""
    parts = []
    for r in runs:
        p = r.summary.get("push")
        if not isinstance(p, dict):
            continue
        items = [f"{label} {p[k]:.4g} {unit}" for k, label, unit in (
            ("step_velocity_error_before_mps", "mean per-step speed error before", "m/s"),
            ("step_velocity_error_after_mps", "after", "m/s"),
            ("step_length_mean_after_m", "mean step length after", "m"))
            if isinstance(p.get(k), (int, float))]
        if items:
            parts.append(f"{r.label}: " + ", ".join(items))
    return (" Push metrics — " + "; ".join(parts) + ".") if parts else ""


def fig_step_length(runs, out_dir):
    """Paper Fig. 7: step length at each step, with the push start marked when there is one."""
    runs = [r for r in runs if r.cycles is not None
            and r.cycles.has("time_s", "steps", "last_step_length_m")]
    series = [(r, *rundata.step_events(r.cycles)) for r in runs]
    series = [s for s in series if len(s[1]) > 0]
    if not series:
        return None
    fig, ax = plt.subplots(figsize=(8.5, 3.4))
    for i, (r, t, length) in enumerate(series):
        label = r.title if len(series) > 1 or r.seed is None else f"{r.title} (seed {r.seed})"
        ax.plot(t, length, ".-", color=f"C{i}", lw=0.8, ms=3, label=label)
    pushes = sorted({p for p in (rundata.push_start(r) for r, _, _ in series) if p is not None})
    for k, p in enumerate(pushes):
        ax.axvline(p, color="C3", ls=":", lw=1.5, label="push starts" if k == 0 else None)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("step length (m)")
    ax.legend(loc="best")
    fig.tight_layout()
    caption = ("Step length in m (last_step_length_m: stance-foot to new stance-foot distance) at "
               "every step, over time in s, like the paper's Fig. 7"
               + (" for " + " and ".join(r.title for r, _, _ in series) if len(series) > 1 else
                  f" ({series[0][0].title})")
               + ". The first switch out of double-support standing is left out."
               + (" Dotted red line: the push starts at "
                  + ", ".join(f"{p:.2f} s" for p in pushes) + "." if pushes else
                  " This run has no push.")
               + push_caption([r for r, _, _ in series]))
    return save(fig, out_dir, "fig7_step_length", "Step length per step", caption)


def speed_column(rows):
    """The table column holding each cell's desired speed, or None."""
    for col in SPEED_COLUMNS:
        if rows and col in rows[0] and any(math.isfinite(rundata.to_float(r[col])) for r in rows):
            return col
    return None


def design_groups(rows, speed_col):
    """{scenario: rows} of the scenarios that were run at two or more desired speeds."""
    groups = collections.OrderedDict()
    for r in rows:
        groups.setdefault(r.get("scenario", "cells"), []).append(r)
    return collections.OrderedDict(
        (k, v) for k, v in groups.items()
        if len({rundata.to_float(r[speed_col]) for r in v} - {math.nan}) >= 2)


def aggregate(rows, speed_col, metric):
    """Per desired speed: (speeds, means, lows, highs) over the seeds that did not fall, and
    (speeds, values) of the cells that fell."""
    by_speed = collections.defaultdict(list)
    fell = ([], [])
    for r in rows:
        v, y = rundata.to_float(r[speed_col]), rundata.to_float(r.get(metric))
        if not (math.isfinite(v) and math.isfinite(y)):
            continue
        if rundata.to_float(r.get("fell")) == 1.0:
            fell[0].append(v)
            fell[1].append(y)
        else:
            by_speed[v].append(y)
    speeds = sorted(by_speed)
    vals = [np.array(by_speed[s]) for s in speeds]
    return (np.array(speeds), np.array([x.mean() for x in vals]),
            np.array([x.min() for x in vals]), np.array([x.max() for x in vals])), fell


def plot_metric(ax, groups, speed_col, metric, style):
    """Draws one metric per design group on ax; True when anything was drawn. Fallen cells
    are crosses, named once per axis in the legend."""
    drawn = False
    fell_named = any(line.get_label() == "fell" for line in ax.get_lines())
    for i, (name, rows) in enumerate(groups.items()):
        (s, mean, lo, hi), fell = aggregate(rows, speed_col, metric)
        if len(s):
            ax.errorbar(s, mean, yerr=[mean - lo, hi - mean], fmt=style, color=f"C{i}", lw=1.2,
                        ms=4, capsize=2, label=f"{name} {metric}")
            drawn = True
        if fell[0]:
            ax.plot(fell[0], fell[1], "x", color=f"C{i}", ms=7, mew=1.5,
                    label=None if fell_named else "fell")
            fell_named = True
    return drawn


def wide_positive_range(ax):
    """True when every plotted y value is positive and they span more than LOG_AXIS_RATIO
    (then a log axis shows them better)."""
    ys = [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()]
    ys = np.concatenate([y for y in ys if y.size] or [np.array([])])
    ys = ys[np.isfinite(ys)]
    return ys.size > 0 and ys.min() > 0 and ys.max() / ys.min() > LOG_AXIS_RATIO


def fig_power_cot(rows, out_dir):
    """Paper Fig. 8: mean electrical power and cost of transport vs desired speed per design."""
    speed_col = speed_column(rows)
    if speed_col is None:
        return None
    groups = design_groups(rows, speed_col)
    panels = [(["power_mean_W"], "mean electrical power (W)"),
              (["cot", "cot_mechanical"], "cost of transport (–)")]
    panels = [(ms, yl) for ms, yl in panels
              if groups and any(m in next(iter(groups.values()))[0] for m in ms)]
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 3.6), squeeze=False)
    drawn = False
    for ax, (metrics, ylabel) in zip(axes[0], panels):
        for metric, style in zip(metrics, ("o-", "s--")):
            drawn |= plot_metric(ax, groups, speed_col, metric, style)
        ax.set_xlabel("desired speed (m/s)")
        ax.set_ylabel(ylabel)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
        if metrics[0] == "cot" and wide_positive_range(ax):
            ax.set_yscale("log")
            ax.yaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
            ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    if not drawn:
        plt.close(fig)
        return None
    fig.tight_layout()
    drawn_metrics = [m for ms, _ in panels for m in ms if m in next(iter(groups.values()))[0]]
    seeds = {r.get("seed") for r in rows}
    what = []
    if "power_mean_W" in drawn_metrics:
        what.append("mean electrical power in W (V·I of the motor model, power_mean_W; left)")
    if "cot" in drawn_metrics or "cot_mechanical" in drawn_metrics:
        what.append("cost of transport, dimensionless ("
                    + ", ".join({"cot": "cot electrical, solid",
                                 "cot_mechanical": "cot_mechanical, dashed"}[m]
                                for m in drawn_metrics if m.startswith("cot")) + ")")
    caption = (" and ".join(what).capitalize() + " against the desired speed in m/s ("
               + speed_col + "), like the paper's Fig. 8, one colour per scenario: "
               + ", ".join(groups) + ". "
               + (f"Markers: mean over {len(seeds)} seeds, bars: min–max. " if len(seeds) > 1
                  else "")
               + "Crosses: cells where the robot fell (left out of the means); cells without a "
               "finite value (COT at 0 m/s: no distance) are left out. A log axis is used when "
               "the COT values span more than a factor of 10.")
    return save(fig, out_dir, "fig8_power_cot", "Power and cost of transport vs speed", caption)
