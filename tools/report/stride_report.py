#!/usr/bin/python3
"""stride report: figures (PNG + SVG) and a self-contained index.html for a run folder
(summary.json, cycles.csv), a sweep folder (table.csv, optional cell run folders) or an
evaluation folder (scorecard.json of `stride evaluate`).

usage: stride_report.py DIR [--out OUT] [--window-start S] [--window S]

Exit codes: 0 written, 2 bad input (no summary.json / table.csv, matplotlib missing).
Run with Debian's /usr/bin/python3 (python3-matplotlib, python3-numpy); `stride report` does.
"""
import argparse
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

MISSING_MATPLOTLIB = ("stride report: {python} cannot import matplotlib/numpy ({error}); install "
                      "the Debian packages: apt-get install python3-matplotlib python3-numpy")
# Scenario name prefixes of the sweep cells each figure draws.
VELOCITY_PREFIXES = ("rigid", "terrain")
PUSH_PREFIXES = ("push",)
TRACKING_PREFIXES = ("rigid",)
# A sweep's parameter columns are dotted keys below one of these roots of the scenario tree.
CONFIG_ROOTS = ("scenario", "robot", "controller", "sim")
# Sweep table columns shown in the page's table (when present), after the parameter columns.
SWEEP_COLUMNS = ("outcome", "fell", "steps", "mean_velocity_mps", "velocity_error_mps",
                 "step_velocity_error_mps", "com_velocity_mean_mps", "com_velocity_std_mps",
                 "stance_slip_rms_mps", "power_mean_W", "cot", "cot_mechanical")


def parse_args(argv):
    """Command-line arguments."""
    p = argparse.ArgumentParser(prog="stride report", description=__doc__.split("\n\n")[0])
    p.add_argument("dir", help="run folder (summary.json) or sweep folder (table.csv)")
    p.add_argument("--out", help="output folder (default: DIR/report)")
    p.add_argument("--window-start", type=float, default=None,
                   help="start of the tracking window in s (default: 2 s after walking starts)")
    p.add_argument("--window", type=float, default=3.0,
                   help="length of the tracking window in s (default: 3)")
    return p.parse_args(argv)


def fail(message):
    """Prints one line to stderr and exits with 2 (bad input)."""
    print(message, file=sys.stderr)
    sys.exit(2)


def import_plotting():
    """Imports the figure module (matplotlib, numpy) or exits 2 naming the Debian packages."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    try:
        import figures  # pylint: disable=import-outside-toplevel
        import rundata  # pylint: disable=import-outside-toplevel
    except ImportError as e:
        fail(MISSING_MATPLOTLIB.format(python=sys.executable, error=e))
    return figures, rundata


def tracking_figures(figures, run, out_dir, args):
    """The Fig. 5 pair (outputs, joints) of one run, those that have data."""
    if run.cycles is None or not run.cycles.has("time_s"):
        return []
    window = figures.choose_window(run.cycles, args.window_start, args.window)
    return [f for f in (figures.fig_output_tracking(run, out_dir, window),
                        figures.fig_joint_tracking(run, out_dir, window)) if f]


def report_run(path, out_dir, args):
    """Figures and page of a run folder; returns the page's path and figure count."""
    figures, rundata = import_plotting()
    import page  # pylint: disable=import-outside-toplevel
    run = rundata.load_run(path)
    figs = tracking_figures(figures, run, out_dir, args)
    figs += [f for f in (figures.fig_velocity([run], out_dir),
                         figures.fig_step_length([run], out_dir)) if f]
    notes = [] if run.cycles is not None else ["No cycles.csv (run made with --no-log)."]
    index = page.write_index(out_dir, f"stride report: {run.label}", os.path.abspath(path),
                             "Run summary (summary.json)", page.summary_table(run.summary),
                             figs, notes)
    return index, len(figs)


def pick(runs, prefixes):
    """One run per scenario whose name starts with one of the prefixes (the first cell with the
    lowest seed; titled by its folder when the scenario has several cells), rigid ground first,
    then by name."""
    by_label = {}
    for r in runs:
        if r.label.startswith(prefixes):
            by_label.setdefault(r.label, []).append(r)
    chosen = []
    for label in sorted(by_label, key=lambda n: (not n.startswith("rigid"), n)):
        cells = by_label[label]
        best = min(cells, key=lambda r: r.seed if isinstance(r.seed, int) else 0)
        if len(cells) > 1:
            best.title = os.path.basename(os.path.normpath(best.path))
        chosen.append(best)
    return chosen


def report_sweep(path, out_dir, args):
    """Figures and page of a sweep folder; returns the page's path and figure count."""
    figures, rundata = import_plotting()
    import page  # pylint: disable=import-outside-toplevel
    rows = rundata.read_table(os.path.join(path, "table.csv"))
    cells = [rundata.load_run(d, label) for d, label in rundata.find_cells(path, rows)]
    figs = []
    tracking = pick(cells, TRACKING_PREFIXES)
    if tracking:
        figs += tracking_figures(figures, tracking[0], out_dir, args)
    figs += [f for f in (figures.fig_velocity(pick(cells, VELOCITY_PREFIXES), out_dir),
                         figures.fig_step_length(pick(cells, PUSH_PREFIXES), out_dir),
                         figures.fig_power_cot(rows, out_dir)) if f]
    header = list(rows[0]) if rows else []
    columns = ([c for c in ("scenario", "seed") if c in header]
               + [c for c in header if "." in c and c.split(".")[0] in CONFIG_ROOTS]
               + [c for c in SWEEP_COLUMNS if c in header])
    notes = [f"{len(rows)} cells in table.csv; {len(cells)} cell run folders found."]
    name = os.path.basename(os.path.abspath(path))
    index = page.write_index(out_dir, f"stride report: sweep {name}", os.path.abspath(path),
                             "Sweep cells (table.csv)", page.sweep_table(rows, columns or header),
                             figs, notes)
    return index, len(figs)


def report_evaluation(path, out_dir, args):  # pylint: disable=unused-argument
    """Figures and page of an evaluation folder (scorecard.json); returns page and count."""
    import json  # pylint: disable=import-outside-toplevel
    import_plotting()
    import page  # pylint: disable=import-outside-toplevel
    import scorecard_figures  # pylint: disable=import-outside-toplevel
    try:
        with open(os.path.join(path, "scorecard.json"), encoding="utf-8") as f:
            card = json.load(f)
        card["controllers"][0]["cells"]  # pylint: disable=pointless-statement
    except (ValueError, KeyError, IndexError, TypeError) as e:
        fail(f"stride report: {path}/scorecard.json: not a scorecard ({e})")
    figs = [f for f in (scorecard_figures.fig_push_success(card, out_dir),
                        scorecard_figures.fig_terrain(card, out_dir),
                        scorecard_figures.fig_energy(card, out_dir)) if f]
    notes = [f"{card['command']} on {card['date']}; {card['trials_per_cell']} trials per cell"
             + (" (quick battery)" if card.get("quick") else "") + ".",
             "Success: " + card["method"]["success"] + "."]
    table = scorecard_figures.headline_table(card) + scorecard_figures.fault_table(card)
    index = page.write_index(out_dir, f"stride report: evaluation {card['benchmark']}",
                             os.path.abspath(path), "Headline (scorecard.json)", table, figs,
                             notes)
    return index, len(figs)


def main(argv):
    """Entry point: checks the folder, writes the report, prints one line."""
    args = parse_args(argv)
    is_evaluation = os.path.isfile(os.path.join(args.dir, "scorecard.json"))
    is_sweep = os.path.isfile(os.path.join(args.dir, "table.csv"))
    if not (is_evaluation or is_sweep or os.path.isfile(os.path.join(args.dir, "summary.json"))):
        fail(f"stride report: {args.dir}: no summary.json (run folder), table.csv (sweep folder) "
             "or scorecard.json (evaluation folder)")
    out_dir = args.out or os.path.join(args.dir, "report")
    os.makedirs(out_dir, exist_ok=True)
    generate = report_evaluation if is_evaluation else report_sweep if is_sweep else report_run
    index, count = generate(args.dir, out_dir, args)
    print(f"report: {count} figures -> {index}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
