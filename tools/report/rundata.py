"""Reading stride run folders (summary.json, config.yaml, cycles.csv) and sweep folders
(table.csv plus, where the sweep kept them, one run folder per cell).

Everything here tolerates missing files and columns: a figure is drawn only when its data
exists, so the report works on runs written before and after a column was added.
"""
import csv
import json
import math
import os
import warnings

import numpy as np

# Columns of cycles.csv the figures may use (read only when present), beside the tracked outputs.
JOINTS = ("right_hip", "right_knee", "left_hip", "left_knee")
CYCLE_COLUMNS = (
    ["time_s", "state", "stance", "steps", "v_des_mps", "v_cmd_mps", "last_step_length_m",
     "com_xd_mps", "stance_foot_xd_mps", "push_force_x_N"]
    + [f"q_des_{j}_rad" for j in JOINTS] + [f"q_{j}_rad" for j in JOINTS])
# A tracked output is a telemetry pair y_des_<name> / y_act_<name>, the convention the metrics
# use for summary.json's output_rms (src/control/walker_telemetry.hpp): an output a controller
# does not track is logged under names that form no pair.
DESIRED_PREFIX, ACTUAL_PREFIX = "y_des_", "y_act_"
# The material under the stance foot (built from the simulation's per-foot telemetry columns, or
# read from an older run folder's `terrain` column, which may hold names instead of numbers).
TERRAIN_COLUMN = "terrain"
TERRAIN_PER_FOOT = ("terrain_right", "terrain_left")  # Side order: stance 0 = right
# WalkState::kWalking in src/core/interfaces.hpp.
STATE_WALKING = 2
# Column names a sweep table may use to point at a cell's run folder (stride sweep writes
# `cell`, the folder's name under cells/).
CELL_DIR_COLUMNS = ("cell", "run_dir", "dir", "path")
CELLS_SUBDIR = "cells"
# How deep below a sweep folder to look for cell run folders.
CELL_SEARCH_DEPTH = 3


def tracked_outputs(header):
    """The names of the output pairs y_des_<name> / y_act_<name> in a header, in its order."""
    names = set(header)
    return [c[len(DESIRED_PREFIX):] for c in header if c.startswith(DESIRED_PREFIX)
            and ACTUAL_PREFIX + c[len(DESIRED_PREFIX):] in names]


class Cycles:
    """The columns of one cycles.csv as numpy arrays (only those present), the tracked outputs
    (see tracked_outputs), plus terrain block names when the `terrain` column holds names or
    config.yaml names the blocks."""

    def __init__(self, columns, terrain_names=None, outputs=()):
        self.columns = columns
        self.terrain_names = terrain_names or {}
        self.outputs = list(outputs)

    def has(self, *names):
        """True when every named column exists and has at least one row."""
        return all(n in self.columns and len(self.columns[n]) > 0 for n in names)

    def __getitem__(self, name):
        return self.columns[name]


class Run:
    """One run folder: its summary (dict, possibly empty), a label (the scenario) and a title
    (what figures call it), and its cycles, read from cycles.csv on first use (None when the
    run was made with --no-log)."""

    def __init__(self, path, summary, label=None):
        self.path = path
        self.summary = summary
        self.label = label or str(summary.get("scenario",
                                              os.path.basename(os.path.normpath(path))))
        self.title = self.label
        self.seed = summary.get("seed")
        self._cycles = None
        self._loaded = False

    @property
    def cycles(self):
        """The run's Cycles, or None without cycles.csv."""
        if not self._loaded:
            self._cycles = load_cycles(self.path)
            self._loaded = True
        return self._cycles


def read_json(path):
    """The parsed JSON object in `path`, or {} when the file is absent or not an object."""
    try:
        with open(path, encoding="utf-8") as f:
            value = json.load(f)
    except (OSError, ValueError):
        return {}
    return value if isinstance(value, dict) else {}


def read_header(path):
    """The column names of a CSV file's first line."""
    with open(path, encoding="utf-8") as f:
        return next(csv.reader([f.readline()]), [])


def load_columns(path, names, dtype=float):
    """Loads the listed column names of a CSV file into a dict of 1-D arrays."""
    header = read_header(path)
    present = [n for n in names if n in header]
    if not present:
        return {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # an empty body ("header only") is a valid, empty run
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=dtype,
                          usecols=[header.index(n) for n in present])
    return {n: data[:, i] for i, n in enumerate(present)}


def load_terrain(path):
    """The material under the stance foot per cycle as block indices, and {index: name} when an
    older `terrain` column holds names."""
    per_foot = load_columns(path, ["stance", *TERRAIN_PER_FOOT])
    if all(n in per_foot for n in ("stance", *TERRAIN_PER_FOOT)):
        right, left = (per_foot[n] for n in TERRAIN_PER_FOOT)
        return np.where(per_foot["stance"] == 0, right, left), {}
    raw = load_columns(path, [TERRAIN_COLUMN], dtype=str).get(TERRAIN_COLUMN)
    if raw is None:
        return None, {}
    try:
        return raw.astype(float), {}
    except ValueError:
        names = list(dict.fromkeys(raw.tolist()))
        index = {n: i for i, n in enumerate(names)}
        return np.array([index[v] for v in raw], dtype=float), dict(enumerate(names))


def terrain_names_from_config(config_path):
    """{material index: name} of the run's terrain catalogue, or {}.

    The terrain columns index sim.terrain.materials in config.yaml's order (-1: rigid floor or
    connector block). Needs python3-yaml; without it the legend shows indices.
    """
    try:
        import yaml  # pylint: disable=import-outside-toplevel
        with open(config_path, encoding="utf-8") as f:
            tree = yaml.safe_load(f)
        materials = tree["sim"]["terrain"]["materials"]
    except Exception:  # pylint: disable=broad-except  (no yaml, no file, no terrain section)
        return {}
    return dict(enumerate(materials)) if isinstance(materials, dict) else {}


def load_cycles(path):
    """The Cycles of a run folder's cycles.csv, or None when there is none."""
    csv_path = os.path.join(path, "cycles.csv")
    if not os.path.isfile(csv_path):
        return None
    outputs = tracked_outputs(read_header(csv_path))
    columns = load_columns(csv_path, CYCLE_COLUMNS
                           + [p + o for o in outputs for p in (DESIRED_PREFIX, ACTUAL_PREFIX)])
    terrain, names = load_terrain(csv_path)
    if terrain is not None:
        columns[TERRAIN_COLUMN] = terrain
        names = names or terrain_names_from_config(os.path.join(path, "config.yaml"))
    return Cycles(columns, names, outputs)


def load_run(path, label=None):
    """A run folder's Run (cycles are read when first used). The label (default:
    summary.json's scenario) names the run in figures."""
    return Run(path, read_json(os.path.join(path, "summary.json")), label)


def read_table(path):
    """A sweep's table.csv as a list of dicts (strings), in file order."""
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def to_float(text):
    """The cell as a float; NaN for empty, null, non-numeric; booleans as 0/1."""
    if text is None:
        return math.nan
    t = str(text).strip().lower()
    if t in ("true", "false"):
        return float(t == "true")
    try:
        return float(t)
    except ValueError:
        return math.nan


def cell_dir_of(sweep_dir, row):
    """The run folder a table row names (a column of CELL_DIR_COLUMNS, as given or under
    cells/), or None."""
    for col in CELL_DIR_COLUMNS:
        value = row.get(col)
        if not value:
            continue
        for candidate in (os.path.join(sweep_dir, CELLS_SUBDIR, value),
                          value if os.path.isabs(value) else os.path.join(sweep_dir, value)):
            if os.path.isfile(os.path.join(candidate, "summary.json")):
                return os.path.normpath(candidate)
    return None


def find_cells(sweep_dir, rows):
    """[(run folder, label)] of a sweep's cells. Folders the table names carry the table's
    `scenario` as label; without such columns, every folder below the sweep folder (up to
    CELL_SEARCH_DEPTH levels) holding a summary.json, labelled by its summary."""
    cells = []
    for row in rows:
        d = cell_dir_of(sweep_dir, row)
        if d is not None:
            cells.append((d, row.get("scenario") or None))
    if cells:
        return cells
    base_depth = os.path.normpath(sweep_dir).count(os.sep)
    for root, subdirs, files in os.walk(sweep_dir):
        depth = os.path.normpath(root).count(os.sep) - base_depth
        if depth >= CELL_SEARCH_DEPTH:
            subdirs[:] = []
        subdirs.sort()
        if depth > 0 and "summary.json" in files:
            cells.append((os.path.normpath(root), None))
    return cells


def walking_start(cycles):
    """Time of the first walking cycle, or the first time stamp when there is none."""
    t = cycles["time_s"]
    if cycles.has("state"):
        walking = np.nonzero(cycles["state"] == STATE_WALKING)[0]
        if len(walking):
            return float(t[walking[0]])
    return float(t[0])


def constant_runs(t, values):
    """Maximal intervals of constant value: a list of (t_start, t_end, value)."""
    if len(t) == 0:
        return []
    change = np.nonzero(np.diff(values) != 0)[0] + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change, [len(t) - 1]))
    return [(float(t[s]), float(t[e]), float(values[s])) for s, e in zip(starts, ends)]


def step_events(cycles):
    """(times, step lengths) at every completed step, from the rows where `steps` increments.

    The first stance switch out of double-support standing is left out: its "length" is the
    standing foot spacing, not a step.
    """
    steps = cycles["steps"]
    idx = np.nonzero(np.diff(steps) > 0)[0] + 1
    idx = idx[steps[idx] > 1]
    return cycles["time_s"][idx], cycles["last_step_length_m"][idx]


def push_start(run):
    """Start time of the push in s: summary.json's push.start_s, else the first cycle with a
    nonzero push_force_x_N; None when the run has no push."""
    push = run.summary.get("push")
    if isinstance(push, dict) and isinstance(push.get("start_s"), (int, float)):
        return float(push["start_s"])
    c = run.cycles
    if c is not None and c.has("push_force_x_N", "time_s"):
        on = np.nonzero(np.abs(c["push_force_x_N"]) > 1e-9)[0]
        if len(on):
            return float(c["time_s"][on[0]])
    return None
