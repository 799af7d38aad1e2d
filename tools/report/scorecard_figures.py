"""Figures and tables of an evaluation folder's scorecard.json (`stride evaluate`,
docs/benchmark.md): every controller on one axis, success rates with their Wilson 95 % bands."""
import html

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figures import save  # noqa: E402

DIRECTIONS = ("fore", "aft", "up", "down")


def push_cells(controller, kind):
    """{direction: [(x, rate, low, high, trials)]} of a controller's push cells of one kind:
    pulses against impulse (N s), held pushes against force (N); judged cells only."""
    out = {}
    for cell in controller["cells"]:
        cond = cell["condition"]
        if cell["battery"] != "push" or cond.get("type") != kind or not cell["trials"]:
            continue
        x = cond["impulse_Ns"] if kind == "pulse" else cond["force_N"]
        low, high = cell["wilson95"]
        out.setdefault(cond["direction"], []).append(
            (x, cell["success_rate"], low, high, cell["trials"]))
    for d in out:
        out[d].sort()
    return out


def fig_push_success(card, out_dir):
    """Success against impulse (pulses) and against force (held), one panel per direction and
    kind, every controller on each, with its Wilson band."""
    controllers = card["controllers"]
    kinds = [k for k in ("pulse", "held") if any(push_cells(c, k) for c in controllers)]
    if not kinds:
        return None
    directions = [d for d in DIRECTIONS
                  if any(d in push_cells(c, k) for c in controllers for k in kinds)]
    fig, axes = plt.subplots(len(kinds), len(directions),
                             figsize=(3.0 * len(directions) + 1.0, 2.6 * len(kinds)),
                             squeeze=False, sharey=True)
    for row, kind in enumerate(kinds):
        for col, d in enumerate(directions):
            ax = axes[row, col]
            for i, c in enumerate(controllers):
                pts = push_cells(c, kind).get(d)
                if not pts:
                    continue
                # Pulses of several durations share an impulse axis: one point per cell.
                x, rate, low, high = (np.array([p[k] for p in pts]) for k in range(4))
                ax.fill_between(x, low, high, color=f"C{i}", alpha=0.15, lw=0)
                ax.plot(x, rate, "o-", color=f"C{i}", ms=3, lw=1.2, label=c["name"])
            ax.set_ylim(-0.03, 1.03)
            ax.set_title(f"{d}, {'pulses' if kind == 'pulse' else 'held'}")
            ax.set_xlabel("impulse (N·s)" if kind == "pulse" else "force (N)")
            if col == 0:
                ax.set_ylabel("success rate")
    axes[0, 0].legend(loc="lower left")
    fig.tight_layout()
    trials = card["trials_per_cell"]
    caption = (f"Share of trials that walked to the end after a propeller push, {trials} trials "
               "per point, push start drawn uniformly over one stride; pulses against impulse "
               "(force × duration), held pushes against force. Bands: Wilson 95 % intervals. "
               "Benchmark " + card["benchmark"] + ".")
    return save(fig, out_dir, "eval_push_success", "Push recovery: success against impulse",
                caption)


def fig_terrain(card, out_dir):
    """Success rate per terrain cell, a bar per controller, Wilson intervals as error bars."""
    controllers = card["controllers"]
    ids = [cell["id"] for cell in controllers[0]["cells"] if cell["battery"] == "terrain"]
    if not ids:
        return None
    fig, ax = plt.subplots(figsize=(max(5.0, 1.1 * len(ids) + 2.0), 3.0))
    width = 0.8 / len(controllers)
    x = np.arange(len(ids))
    for i, c in enumerate(controllers):
        cells = {cell["id"]: cell for cell in c["cells"]}
        rate = np.array([cells[k]["success_rate"] if cells[k]["trials"] else np.nan for k in ids],
                        dtype=float)
        low = np.array([cells[k]["wilson95"][0] if cells[k]["trials"] else np.nan for k in ids])
        high = np.array([cells[k]["wilson95"][1] if cells[k]["trials"] else np.nan for k in ids])
        ax.bar(x + (i - (len(controllers) - 1) / 2) * width, rate, width, color=f"C{i}",
               yerr=[rate - low, high - rate], capsize=2, label=c["name"])
    ax.set_xticks(x)
    ax.set_xticklabels([k.removeprefix("terrain_").replace("_", " ") for k in ids], rotation=20,
                       ha="right")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate")
    ax.legend(loc="lower left", ncol=len(controllers))
    fig.tight_layout()
    caption = (f"Share of {card['trials_per_cell']} trials per terrain that walked to the end "
               "within the cell's speed bound; error bars: Wilson 95 % intervals.")
    return save(fig, out_dir, "eval_terrain", "Terrains: success rate", caption)


def fig_energy(card, out_dir):
    """Mean electrical power and cost of transport against the desired speed (the speed
    battery), every controller on one axis; speeds where no trial walked are left out."""
    controllers = card["controllers"]
    series = []
    for c in controllers:
        pts = sorted((cell["condition"]["speed_mps"], cell["metrics"]["power_mean_W"],
                      cell["metrics"]["cot"])
                     for cell in c["cells"]
                     if cell["battery"] == "speed" and cell["metrics"]["power_mean_W"] is not None)
        series.append(pts)
    if not any(series):
        return None
    fig, (ax_p, ax_c) = plt.subplots(1, 2, figsize=(8.0, 2.8))
    for i, (c, pts) in enumerate(zip(controllers, series)):
        if not pts:
            continue
        v = np.array([p[0] for p in pts])
        ax_p.plot(v, [p[1] for p in pts], "o-", color=f"C{i}", ms=3, label=c["name"])
        cot = [(x, p[2]) for x, p in zip(v, pts) if p[2] is not None]
        if cot:
            ax_c.plot([x for x, _ in cot], [y for _, y in cot], "o-", color=f"C{i}", ms=3,
                      label=c["name"])
    ax_p.set_xlabel("desired speed (m/s)")
    ax_p.set_ylabel("electrical power (W)")
    ax_c.set_xlabel("desired speed (m/s)")
    ax_c.set_ylabel("cost of transport (–)")
    ax_c.set_yscale("log")
    ax_p.legend(loc="upper center")
    fig.tight_layout()
    caption = ("Mean electrical power of the four motors and cost of transport (electrical "
               "energy / (mass × g × distance), docs/metrics.md) over each speed cell's last half, "
               "mean over the trials that walked. Near 0 m/s the COT grows without bound.")
    return save(fig, out_dir, "eval_energy", "Energy: power and COT against speed", caption)


def fault_table(card):
    """HTML table: a row per fault cell, a column per controller, successes/trials (interval) and
    what the failures were."""
    controllers = card["controllers"]
    ids = [cell["id"] for cell in controllers[0]["cells"] if cell["battery"] == "faults"]
    if not ids:
        return ""
    head = "".join(f"<th>{html.escape(c['name'])}</th>" for c in controllers)
    rows = ""
    for k in ids:
        tds = ""
        for c in controllers:
            cell = next(x for x in c["cells"] if x["id"] == k)
            if not cell["trials"]:
                tds += "<td>not run</td>"
                continue
            low, high = cell["wilson95"]
            why = ", ".join(f"{html.escape(w)} ×{n}" for w, n in cell["failures"].items())
            tds += (f"<td>{cell['successes']}/{cell['trials']} ({low:.2f}–{high:.2f})"
                    + (f"<br><small>{why}</small>" if why else "") + "</td>")
        rows += f"<tr><td>{html.escape(k.removeprefix('faults_'))}</td>{tds}</tr>"
    return ("<h2>Faults: handled (recovered or safe state in time)</h2>"
            f"<table><tr><th>fault</th>{head}</tr>{rows}</table>")


def headline_table(card):
    """HTML table of the headline numbers, controllers side by side."""
    controllers = card["controllers"]
    head = "".join(f"<th>{html.escape(c['name'])}</th>" for c in controllers)

    def num(v, digits=3):
        return "—" if v is None else f"{v:.{digits}f}"

    def pair(h, key):
        return f"{num(h[key]['fore'], 0)} / {num(h[key]['aft'], 0)}"

    def rate(h, key):
        if h[key + "_rate"] is None:
            return "—"
        low, high = h[key + "_wilson95"]
        return f"{h[key + '_rate']:.2f} ({low:.2f}–{high:.2f})"

    rows = [("largest held push ≥ 95 %, fore / aft (N)", lambda h: pair(h, "held_push_95_N")),
            ("largest 1 s pulse ≥ 95 %, fore / aft (N)", lambda h: pair(h, "pulse_1s_95_N")),
            ("terrain success", lambda h: rate(h, "terrain_success")),
            ("randomized-model success", lambda h: rate(h, "randomized_success")),
            ("faults handled", lambda h: rate(h, "fault_handled")),
            ("speed error, mean over speeds (m/s)", lambda h: num(h["speed_error_mps"])),
            ("COT at 0.2 m/s", lambda h: num(h["cot_at_0p2"], 2))]
    body = "".join(
        f"<tr><td>{html.escape(label)}</td>"
        + "".join(f"<td>{html.escape(f(c['headline']))}</td>" for c in controllers) + "</tr>"
        for label, f in rows)
    return f"<table><tr><th></th>{head}</tr>{body}</table>"
