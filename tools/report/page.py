"""index.html: a self-contained page (inline CSS and script, relative image paths, nothing
fetched from the network) with a summary table and every figure with its caption.

The page's script marks each <img> with data-loaded="yes"/"no" once the page has loaded and
writes "figures loaded: N/M" into <pre id="status">, so a headless browser's DOM dump shows
whether every figure rendered (tests/app/report_browser_test.sh).
"""
import html
import math
import os

# Unit of a summary key, from its suffix (the repository's naming convention).
UNIT_SUFFIXES = (("_mps", "m/s"), ("_radps", "rad/s"), ("_rad", "rad"), ("_Nm", "N·m"),
                 ("_m", "m"), ("_s", "s"), ("_J", "J"), ("_W", "W"), ("_N", "N"), ("_V", "V"),
                 ("_A", "A"))
MAX_TABLE_ROWS = 200

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 64em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
table { border-collapse: collapse; font-size: 0.85em; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #444; max-width: 60em; }
pre#status { color: #666; font-size: 0.8em; }
.scroll { overflow-x: auto; }
"""

SCRIPT = """
function strideMarkFigures() {
  var imgs = document.querySelectorAll('img');
  var loaded = 0;
  imgs.forEach(function (img) {
    var ok = img.complete && img.naturalWidth > 0;
    img.setAttribute('data-loaded', ok ? 'yes' : 'no');
    if (ok) loaded++;
  });
  document.getElementById('status').textContent =
      'figures loaded: ' + loaded + '/' + imgs.length;
}
window.addEventListener('load', strideMarkFigures);
"""


ESTIMATED_SUFFIX = "_estimated"  # a value from the motor model: its unit is before the suffix


def unit_of(key):
    """The unit implied by a key's suffix, or ''."""
    leaf = key.rsplit(".", 1)[-1]
    leaf = leaf[:-len(ESTIMATED_SUFFIX)] if leaf.endswith(ESTIMATED_SUFFIX) else leaf
    return next((u for suffix, u in UNIT_SUFFIXES if leaf.endswith(suffix)), "")


def flatten(tree, prefix=""):
    """[(dotted key, leaf value)] of a nested dict, in sorted key order."""
    items = []
    for key in sorted(tree):
        value = tree[key]
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            items.extend(flatten(value, name + "."))
        else:
            items.append((name, value))
    return items


def fmt(value):
    """A table cell's text: numbers to 4 significant digits, null as '–'."""
    if value is None or value == "":
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}" if math.isfinite(value) else str(value)
    return str(value)


def is_number(text):
    """True when the cell text reads as a number."""
    try:
        float(text)
        return True
    except (TypeError, ValueError):
        return False


def cell(text):
    """A <td>, right-aligned when numeric."""
    cls = ' class="num"' if is_number(text) else ""
    return f"<td{cls}>{html.escape(text)}</td>"


def summary_table(summary):
    """HTML table of a run's summary.json: metric, value, unit."""
    rows = "".join(f"<tr><td>{html.escape(k)}</td>{cell(fmt(v))}<td>{html.escape(unit_of(k))}"
                   "</td></tr>" for k, v in flatten(summary))
    return f"<table><tr><th>metric</th><th>value</th><th>unit</th></tr>{rows}</table>"


def sweep_table(rows, columns):
    """HTML table of a sweep's cells (the listed columns), at most MAX_TABLE_ROWS rows."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = ""
    for r in rows[:MAX_TABLE_ROWS]:
        texts = [fmt(float(r[c])) if is_number(r.get(c)) else fmt(r.get(c)) for c in columns]
        body += "<tr>" + "".join(cell(t) for t in texts) + "</tr>"
    more = (f"<p>… {len(rows) - MAX_TABLE_ROWS} more rows in table.csv.</p>"
            if len(rows) > MAX_TABLE_ROWS else "")
    return f'<div class="scroll"><table><tr>{head}</tr>{body}</table></div>{more}'


def figure_html(number, fig):
    """One <figure>: the PNG through <img> (it paints at once; the SVGs of long runs hold tens of
    thousands of points), links to both files, the caption."""
    stem = html.escape(fig.stem)
    return (f'<figure id="{stem}"><h2>Figure {number}: {html.escape(fig.title)}</h2>'
            f'<img src="{stem}.png" alt="{html.escape(fig.title)}">'
            f"<figcaption>{html.escape(fig.caption)} "
            f'(<a href="{stem}.svg">SVG</a>, <a href="{stem}.png">PNG</a>)</figcaption></figure>')


def write_index(out_dir, title, source, table_title, table_html, figures, notes):
    """Writes out_dir/index.html and returns its path."""
    figs = "".join(figure_html(i + 1, f) for i, f in enumerate(figures))
    if not figures:
        figs = "<p>No figure: this folder has no per-cycle log (cycles.csv) or sweep table data " \
               "the figures need.</p>"
    notes_html = "".join(f"<li>{html.escape(n)}</li>" for n in notes)
    page = (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>"
        f"<h1>{html.escape(title)}</h1>"
        f"<p>Source: <code>{html.escape(source)}</code>. {len(figures)} figures "
        "(each as SVG and PNG in this folder).</p>"
        + (f"<ul>{notes_html}</ul>" if notes else "")
        + ('<p id="run-page"><a href="run.html">Animated run page</a>: the side view of the '
           "robot replayed from the log, with the main signals (<code>stride page</code>).</p>"
           if os.path.isfile(os.path.join(out_dir, "run.html")) else "")
        + f"<h2>{html.escape(table_title)}</h2>{table_html}{figs}"
        f'<pre id="status" data-figures="{len(figures)}">figures loaded: (script did not run)</pre>'
        f"<script>{SCRIPT}</script></body></html>\n")
    path = os.path.join(out_dir, "index.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write(page)
    return path
