"""The static review page's caption and legend: HTML beside the meshcat canvas.

:func:`with_caption` adds to a static meshcat page (:func:`planner.view.scene.drawn_page`)
a caption box that follows the animation: each plan's :meth:`StateOverlay.caption` lines
and its 2-D panel (:func:`panel_svg`: sections, contact points and CoM to scale) for the
state on screen (state ``i`` from animation time ``t``: ``floor(t fps / F)``, with
``F`` frames per state), a note when a compared plan is shorter (it stays at its last
state), and a legend of every colour and glyph. The captions are data in the page (no
Python at view time); PNGs taken from the page show them.
"""

from __future__ import annotations

import html
import json

import numpy as np

from .overlay import heading_arrow
from .palette import (
    LEGEND,
    NOMINAL_REGION_COLOR,
    NOT_ROBUST_COLOR,
    ROBUST_COLOR,
    ROBUST_REGION_COLOR,
    css,
    verdict_color,
)

_BOX = (
    "position:absolute;left:8px;z-index:10;pointer-events:none;background:rgba(255,255,255,0.88);"
    "font:13px/1.35 sans-serif;color:#111;padding:6px 9px;border-radius:4px;max-width:46%"
)


#: Side (px) of the 2-D panel drawn under each caption.
PANEL_PX = 200


def panel_svg(o, size: int = PANEL_PX) -> str:
    """The state's 2-D panel as inline SVG: to scale, world x right and y up, the nominal
    and robust sections, the contact points, the CoM's projection, the root's heading (an
    arrow from the CoM), axes with world coordinates in metres and a 10 cm scale bar.
    Empty for a state without contacts."""
    if not len(o.points):
        return ""
    parts = [p for p in (o.nominal_section, o.points[:, :2], o.com[None, :2]) if len(p)]
    pts = np.vstack(parts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = max(float(np.max(hi - lo)), 0.05) * 1.15
    centre = 0.5 * (lo + hi)
    scale = size / span

    def xy(p) -> tuple[float, float]:
        return size / 2 + scale * (p[0] - centre[0]), size / 2 - scale * (p[1] - centre[1])

    def polygon(poly, colour: str, opacity: float) -> str:
        if len(poly) < 3:
            return ""
        coords = " ".join(f"{x:.1f},{y:.1f}" for x, y in map(xy, poly))
        return f'<polygon points="{coords}" fill="{colour}" fill-opacity="{opacity}" stroke="{colour}"/>'

    body = [
        polygon(o.nominal_section, css(NOMINAL_REGION_COLOR), 0.35),
        polygon(o.robust_section, css(ROBUST_REGION_COLOR), 0.55),
    ]
    body += [f'<rect x="{x - 2:.1f}" y="{y - 2:.1f}" width="4" height="4" fill="#000"/>' for x, y in map(xy, o.points)]
    cx, cy = xy(o.com)
    colour = css(verdict_color(o.robust))
    body.append(f'<circle cx="{cx:.1f}" cy="{cy:.1f}" r="5" fill="{colour}" stroke="#000"/>')
    (ax_, ay_), (bx, by) = map(xy, heading_arrow(o, 0.2 * span))
    body.append(
        f'<line class="heading" x1="{ax_:.1f}" y1="{ay_:.1f}" x2="{bx:.1f}" y2="{by:.1f}" stroke="#000" '
        f'stroke-width="1.5" marker-end="url(#review-arrow)"/>'
        f'<text x="{bx + 3:.1f}" y="{by - 3:.1f}" font-size="9">heading {o.heading_deg:.0f}°</text>'
    )
    body += _axes(centre, span, size, xy)
    bar = 0.1 * scale  # top right, clear of the axes' ticks
    body.append(f'<line x1="{size - 6 - bar:.1f}" y1="8" x2="{size - 6}" y2="8" stroke="#000" stroke-width="2"/>')
    body.append(f'<text x="{size - 6 - bar:.1f}" y="20" font-size="10">10 cm</text>')
    arrow = (
        '<defs><marker id="review-arrow" markerWidth="8" markerHeight="8" refX="6" refY="3" orient="auto">'
        '<path d="M0,0 L6,3 L0,6 z" fill="#000"/></marker></defs>'
    )
    return (
        f'<svg class="review-panel" width="{size}" height="{size}" viewBox="0 0 {size} {size}" '
        f'style="background:#fff;border:1px solid #ccc;margin-top:4px">{arrow}{"".join(body)}</svg>'
    )


def _axes(centre: np.ndarray, span: float, size: int, xy) -> list[str]:
    """Ticks with world coordinates (m) along the bottom (x) and the left (y) edges."""
    step = next(s for s in (0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0) if span / s <= 6)
    out = []
    for axis in (0, 1):
        lo, hi = centre[axis] - span / 2, centre[axis] + span / 2
        for v in np.arange(np.ceil(lo / step) * step, hi, step):
            p = np.array(centre, float)
            p[axis] = v
            px, py = xy(p)
            if (axis == 0 and px < 30) or (axis == 1 and py > size - 30):
                continue  # the corner where both axes meet stays clear
            label = f"{v:.2f}".rstrip("0").rstrip(".") if abs(v) > 1e-9 else "0"
            if axis == 0:
                out.append(f'<line x1="{px:.1f}" y1="{size}" x2="{px:.1f}" y2="{size - 4}" stroke="#888"/>')
                out.append(
                    f'<text class="tick-x" x="{px + 2:.1f}" y="{size - 16}" font-size="8" fill="#555">{label}</text>'
                )
            else:
                out.append(f'<line x1="0" y1="{py:.1f}" x2="4" y2="{py:.1f}" stroke="#888"/>')
                out.append(f'<text class="tick-y" x="6" y="{py - 2:.1f}" font-size="8" fill="#555">{label}</text>')
    out.append(f'<text x="{size - 30}" y="{size - 26}" font-size="9" fill="#555">x (m)</text>')
    out.append('<text x="6" y="12" font-size="9" fill="#555">y (m)</text>')
    return out


def caption_html(scenes, fps: int, frames_per_state: int, commands: int = 0) -> str:
    """The caption and legend elements and the script that keeps the caption current."""
    plans = []
    for scene in scenes:
        label = html.escape(scene.name)
        lines = []
        for o in scene.overlays:
            first, *rest = (html.escape(t) for t in o.caption())
            lines.append("<br>".join([f"<b>{first}</b>", *rest]) + "<br>" + panel_svg(o))
        plans.append({"label": label, "lines": lines, "robust": [bool(o.robust) for o in scene.overlays]})
    legend = "".join(
        f'<div><span style="display:inline-block;width:11px;height:11px;background:{css(c)};'
        f'margin-right:6px;vertical-align:-1px"></span>{html.escape(t)}</div>'
        for c, t in LEGEND
    )
    colours = {"robust": css(ROBUST_COLOR), "not": css(NOT_ROBUST_COLOR)}
    data = json.dumps({"plans": plans, "fps": fps, "F": frames_per_state, "colours": colours, "commands": commands})
    return f"""
<div id="review-caption" style="{_BOX};top:8px"></div>
<div id="review-legend" style="{_BOX};bottom:8px">{legend}</div>
<script>
(function () {{
  const D = {data};
  const box = document.getElementById("review-caption");
  let loading = document.getElementById("review-loading");
  let shown = null;
  function now() {{
    const a = (window.viewer && viewer.animator) ? viewer.animator.actions : [];
    return a.reduce((m, x) => Math.max(m, x.time), 0);
  }}
  function update() {{
    if (loading && (window.__handled || 0) >= D.commands) {{
      loading.remove();
      loading = null;
    }}
    const i = Math.floor(now() * D.fps / D.F + 1e-6);
    if (i !== shown) {{
      shown = i;
      box.innerHTML = D.plans.map((p) => {{
        const n = p.lines.length, j = Math.min(i, n - 1);
        const head = i >= n ? "<i>" + p.label + " has " + n + " states: held at its last</i><br>" : "";
        const colour = p.robust[j] ? D.colours.robust : D.colours.not;
        const style = "border-left:4px solid " + colour + ";padding-left:6px;margin:2px 0";
        return '<div style="' + style + '">' + head + p.lines[j] + "</div>";
      }}).join("");
      box.dataset.state = String(i);
    }}
    requestAnimationFrame(update);
  }}
  update();
}})();
</script>
"""


#: What the page shows until every drawing command has run (the scene stays hidden).
LOADING = "loading the scene ..."


def with_caption(page: str, scenes, fps: int, frames_per_state: int) -> str:
    """``page`` (a static meshcat page instrumented by :func:`planner.view.browser.instrument`)
    with a "loading" note at the top of its body, removed once every drawing command has
    run, and :func:`caption_html` before ``</body>``."""
    from .browser import HANDLED

    at, body = page.rfind("</body>"), page.find("<body")
    if at < 0 or body < 0:
        raise ValueError("page is not an HTML page with <body> and </body> tags")
    start = page.index(">", body) + 1
    note = f'<div id="review-loading" style="{_BOX};top:8px;z-index:20">{LOADING}</div>'
    caption = caption_html(scenes, fps, frames_per_state, page.count(HANDLED))
    return page[:start] + note + page[start:at] + caption + page[at:]
