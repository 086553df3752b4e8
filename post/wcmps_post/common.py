"""Helpers every report module shares: the matplotlib set-up and figure finishing, number
formatting for the HTML tables, figure markup, the page writer and physical constants."""

from __future__ import annotations

import html
import math
import numbers
import os
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported: the figure modules draw with it)

#: Gravitational acceleration, m/s².
G = 9.81
#: Resolution of the saved figures, dots per inch.
DPI = 110


# --- figures ---------------------------------------------------------------------------------------


def slug(v) -> str:
    """A value as a file-name part: `0.5` → `0p5`."""
    return str(v).replace(".", "p").replace("/", "_").replace(" ", "_")


def colours(n):
    """n colours along viridis (the spacing or group order of a figure)."""
    cmap = plt.get_cmap("viridis")
    return [cmap(0.85 * k / max(1, n - 1)) for k in range(n)]


def style_axes(ax, xlabel=None, ylabel=None, title=None, *, fontsize=10, legend=7, loc=None, grid=0.3,
               which="major"):
    """Labels, title (at fontsize), grid (alpha, `which` lines; None: none) and legend (its font size;
    None: none) of one panel."""
    if xlabel is not None:
        ax.set_xlabel(xlabel)
    if ylabel is not None:
        ax.set_ylabel(ylabel)
    if title is not None:
        ax.set_title(title, fontsize=fontsize)
    if grid is not None:
        ax.grid(which=which, alpha=grid)
    if legend is not None:
        ax.legend(fontsize=legend, **({"loc": loc} if loc else {}))


def finish(fig, path: Path) -> Path:
    """Lay out, save (at DPI) and close a figure; returns the path."""
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# --- HTML ------------------------------------------------------------------------------------------


def num(v, fmt="{:.3f}", none="—") -> str:
    """A number for a table cell; `none` for None, a non-number or a non-finite value."""
    if v is None or not isinstance(v, numbers.Real) or not math.isfinite(v):
        return none
    return fmt.format(v)


def pct(v) -> str:
    """A fraction as a percentage: two decimals under 1 %, one above."""
    return num(v, "{:.2%}") if v is not None and math.isfinite(v) and abs(v) < 0.01 else num(v, "{:.1%}")


def plain(label: str) -> str:
    """A matplotlib (TeX) label as plain text for HTML: `$t^{1/5}$` → `t^(1/5)`."""
    return label.replace("$", "").replace("^{", "^(").replace("}", ")")


def img(path: Path, alt: str, width: str = "100%", caption: str | None = None) -> str:
    """A figure with its caption (plain text; `alt` when not given), by file name (the page sits
    beside its figures)."""
    return (f'<figure><img src="{html.escape(path.name)}" alt="{html.escape(alt)}" style="max-width:{width}">'
            f"<figcaption>{html.escape(alt if caption is None else caption)}</figcaption></figure>")


def write_page(out: Path, title: str, css: str, body: list) -> Path:
    """out/index.html: the report page titled `wcmps report: <title>` with the given body parts."""
    index = out / "index.html"
    index.write_text("<!DOCTYPE html><html><head><meta charset='utf-8'><title>wcmps report: "
                     + html.escape(title) + f"</title><style>{css}</style></head><body>"
                     + "\n".join(body) + "</body></html>\n")
    return index


def notes_html(notes: list) -> str:
    """The report's closing list of notes (things that failed or are missing)."""
    return "<h2>Notes</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>"
