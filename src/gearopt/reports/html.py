"""HTML helpers shared by the reports: stylesheet, escaping, plotly rendering."""

from __future__ import annotations

import html
import math

# --------------------------------------------------------------------------------------
# page


CSS = """
body { font-family: -apple-system, 'Segoe UI', Roboto, Helvetica, Arial, sans-serif; margin: 1.5em auto;
       max-width: 1250px; color: #222; padding: 0 1em; }
h1 { margin-bottom: 0.2em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
p.meta { color: #555; margin-top: 0; } .note { background: #fff4e0; border-left: 4px solid #f0a030;
       padding: 0.4em 0.8em; margin: 0.6em 0; } .figure { margin: 0.5em 0 1em 0; }
table.summary { border-collapse: collapse; } table.summary td, table.summary th { border: 1px solid #ccc;
       padding: 2px 8px; text-align: right; }
.answer { border: 1px solid #9fb3c8; background: #f4f8fb; border-radius: 6px; padding: 0.5em 1em 0.7em;
       margin: 0.8em 0 1.2em 0; } .answer h2 { margin-top: 0.2em; border: none; font-size: 1.15em; }
.answer dl { display: grid; grid-template-columns: repeat(auto-fill, minmax(220px, 1fr)); gap: 0.2em 1.2em;
       margin: 0.3em 0; } .answer dt { color: #556; font-size: 0.85em; }
.answer dd { margin: 0 0 0.3em 0; font-weight: 600; } .answer p { margin: 0.3em 0; }
.scroll { overflow-x: auto; max-width: 100%; } pre { overflow-x: auto; }
details.appendix { margin-top: 2em; border-top: 1px solid #ccc; padding-top: 0.5em; }
details.appendix > summary { cursor: pointer; font-weight: 600; font-size: 1.15em; }
"""


def esc(s):
    return html.escape(str(s), quote=True)


def answer_card(items, title="The answer", extra=""):
    """The compact card of the key results a report opens with: ``items`` are
    ``(label, text)`` pairs (empty texts are skipped), ``extra`` is HTML after them."""
    cells = "".join(f"<div><dt>{esc(k)}</dt><dd>{esc(v)}</dd></div>" for k, v in items
                    if v not in (None, ""))
    return (f"<section class='answer' id='answer'><h2>{esc(title)}</h2><dl>{cells}</dl>"
            f"{extra}</section>")


def scroll(inner):
    """``inner`` (a table) in a box that scrolls sideways instead of widening the page."""
    return f"<div class='scroll'>{inner}</div>"


def appendix(title, inner):
    """A collapsed ``<details>`` section (input tables, raw JSON) at the end of a report."""
    return f"<details class='appendix'><summary>{esc(title)}</summary>{inner}</details>"


def render(fig, div_id, first):
    import plotly.io as pio

    return pio.to_html(fig, include_plotlyjs=bool(first), full_html=False, div_id=div_id,
                       default_width="100%", default_height=f"{int(fig.layout.height or 500)}px",
                       config={"displaylogo": False, "responsive": True})


#: colours of the tooth counts (and tip-width levels) in every campaign figure
PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b",
           "#e377c2", "#7f7f7f", "#bcbd22")
TEMPLATE = "plotly_white"


def color(i):
    """The ``i``-th colour of :data:`PALETTE` (cycled)."""
    return PALETTE[i % len(PALETTE)]


def is_finite(v):
    """True for a value that converts to a finite float."""
    try:
        return math.isfinite(float(v))
    except (TypeError, ValueError):
        return False


def is_missing(v):
    """True for ``None`` and NaN (an empty CSV cell)."""
    return v is None or (isinstance(v, float) and math.isnan(v))
