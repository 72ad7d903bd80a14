"""The study summary: one list of blocks rendered to Markdown and to a
self-contained HTML page (figures embedded as base64 PNG).

Every number and every statement in the blocks comes from the sweep tables
(via :mod:`terradyn.study.findings`), never from hand-written text; the
text around them only names what is shown.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from terradyn.design.ranking import column
from terradyn.study.findings import classify_shapes, summarize_angle

__all__ = ["Block", "angle_blocks", "render_html", "render_markdown"]


@dataclass(frozen=True)
class Block:
    """A piece of the summary: ``kind`` is heading, text, table or figure.

    ``content`` is the text, a ``(header, rows)`` pair for tables, or
    ``(caption, path)`` for figures.
    """

    kind: str
    content: object
    level: int = 2


def _controls_text(table, row):
    names = sorted(
        (n for n in table.column_names if n.startswith("control_")),
        key=lambda n: int(n.split("_")[1]),
    )
    return ", ".join(f"{column(table, n)[row]:g}" for n in names)


def angle_blocks(table, *, intrusion_angles, k=3, title_suffix=""):
    """Per-angle tables of the extremes by force and by stress, one per
    intrusion angle [rad]."""
    blocks = []
    shapes = column(table, "shape")
    fz, stress, area = (column(table, n) for n in ("fz_N", "stress_Pa", "area_m2"))
    names = sorted(
        (n for n in table.column_names if n.startswith("control_")),
        key=lambda n: int(n.split("_")[1]),
    )
    controls = np.stack([column(table, n) for n in names], axis=1)
    classes = classify_shapes(controls)
    header = [
        "rank",
        "shape",
        "class",
        "control depths [cm]",
        "Fz [N]",
        "area [cm^2]",
        "stress [kPa]",
    ]
    for angle in intrusion_angles:
        summary = summarize_angle(table, angle, k=k)
        blocks.append(Block("heading", f"gamma = {summary.gamma_deg:g} deg{title_suffix}", 3))
        rows = []
        for label, chosen in (
            ("most force", summary.top_force),
            ("least force", summary.bottom_force),
            ("most stress", summary.top_stress),
            ("least stress", summary.bottom_stress),
        ):
            for j, r in enumerate(chosen):
                rows.append(
                    [
                        f"{label} #{j + 1}",
                        f"{int(shapes[r])}",
                        classes[r],
                        _controls_text(table, r),
                        f"{fz[r]:.4g}",
                        f"{area[r] * 1e4:.4g}",
                        f"{stress[r] / 1e3:.4g}",
                    ]
                )
        blocks.append(Block("table", (header, rows)))
        front = summary.pareto
        blocks.append(
            Block(
                "text",
                f"Pareto front of force against area: {len(front)} shapes "
                f"({', '.join(str(int(shapes[r])) for r in front[:12])}"
                f"{', ...' if len(front) > 12 else ''}). Spearman rank correlation of Fz with "
                f"contact area over all shapes: {summary.force_area_spearman:+.2f}.",
            )
        )
    return blocks


def _markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]

    def cell(value):  # a pipe inside a cell would end it
        return str(value).replace("|", "\\|")

    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def render_markdown(blocks, *, base=None):
    """Markdown text; figures link to their files (relative to ``base``)."""
    out = []
    for block in blocks:
        if block.kind == "heading":
            out.append("#" * block.level + " " + block.content)
        elif block.kind == "text":
            out.append(block.content)
        elif block.kind == "table":
            out.append(_markdown_table(*block.content))
        elif block.kind == "figure":
            caption, path = block.content
            path = Path(path)
            link = path.relative_to(base) if base is not None else path
            out.append(f"![{caption}]({link.as_posix()})\n\n*{caption}*")
        else:
            raise ValueError(f"block: unknown kind {block.kind!r}")
    return "\n\n".join(out) + "\n"


_STYLE = (
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}"
    "td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}th{background:#eee}"
    "img{max-width:100%}figure{margin:1em 0}figcaption{font-style:italic;font-size:0.9em}"
)


def render_html(blocks, *, title):
    """One self-contained HTML page (PNG figures embedded as base64)."""
    out = [
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
        f"</title><style>{_STYLE}</style></head><body>"
    ]
    for block in blocks:
        if block.kind == "heading":
            level = min(6, block.level)
            out.append(f"<h{level}>{html.escape(block.content)}</h{level}>")
        elif block.kind == "text":
            out.append(f"<p>{html.escape(block.content)}</p>")
        elif block.kind == "table":
            header, rows = block.content
            cells = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
            body = "".join(
                "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>"
                for row in rows
            )
            out.append(f"<table><tr>{cells}</tr>{body}</table>")
        elif block.kind == "figure":
            caption, path = block.content
            data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
            out.append(
                f"<figure><img alt='{html.escape(caption)}' src='data:image/png;base64,{data}'>"
                f"<figcaption>{html.escape(caption)}</figcaption></figure>"
            )
        else:
            raise ValueError(f"block: unknown kind {block.kind!r}")
    out.append("</body></html>")
    return "\n".join(out) + "\n"
