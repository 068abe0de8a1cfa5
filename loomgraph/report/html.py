"""Small helpers that write a self-contained HTML page: inline CSS, images as data URIs.

No scripts, no external resources: the file opens the same way from a disk,
an e-mail attachment or a CI artefact.
"""

from __future__ import annotations

import base64
import html
import math
from typing import Any, Iterable, Sequence

CSS = """
body { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2em auto;
       max-width: 1200px; padding: 0 1em; color: #1d2329; }
h1 { font-size: 1.6em; margin-bottom: .2em; } h2 { border-bottom: 1px solid #d0d7de;
     padding-bottom: .2em; margin-top: 2em; } h3 { margin-bottom: .3em; }
table { border-collapse: collapse; margin: .6em 0 1.2em; font-size: 13px; }
th, td { border: 1px solid #d0d7de; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f3f5f7; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.best td { background: #e9f7ec; }
pre { background: #f6f8fa; padding: .6em .8em; overflow-x: auto; font-size: 12px; margin: .2em 0; }
.thesis { border-left: 4px solid #8250df; background: #f8f5ff; padding: .5em 1em; margin: 1em 0; }
.meta { color: #57606a; } .bad { color: #cf222e; } .ok { color: #1a7f37; }
figure { margin: 1em 0; } figcaption { color: #57606a; font-size: 12px; }
img.plot { max-width: 100%; border: 1px solid #eaeef2; }
.probes { display: flex; flex-wrap: wrap; gap: 10px; margin-bottom: 6px; }
.probe-row { width: 110px; margin: 0; font-size: 12px; color: #555; }
.probes figure { margin: 0; width: 136px; } .probes img { width: 128px;
  image-rendering: pixelated; border: 1px solid #eaeef2; }
details > summary { cursor: pointer; color: #0969da; }
"""


def esc(value: Any) -> str:
    return html.escape("" if value is None else str(value))


def fmt(value: Any, digits: int = 3) -> str:
    if value is None or value == "":
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value))
        return f"{value:.{digits}g}"
    if isinstance(value, dict):
        return ", ".join(f"{k}={v}" for k, v in value.items()) or "–"
    return str(value)


def table(rows: Sequence[dict[str, Any]], columns: Sequence[str] | None = None,
          headers: dict[str, str] | None = None, best: Iterable[int] = (),
          css_class: str = "") -> str:
    """An HTML table of ``rows``; numbers right-aligned; rows in ``best`` highlighted."""
    if not rows:
        return "<p class='meta'>(none)</p>"
    columns = list(columns or rows[0].keys())
    headers = headers or {}
    best = set(best)
    out = [f"<table class='{css_class}'><thead><tr>"]
    out += [f"<th>{esc(headers.get(c, c))}</th>" for c in columns]
    out.append("</tr></thead><tbody>")
    for i, row in enumerate(rows):
        out.append("<tr class='best'>" if i in best else "<tr>")
        for c in columns:
            value = row.get(c)
            num = isinstance(value, (int, float)) and not isinstance(value, bool)
            out.append(f"<td class='num'>{esc(fmt(value))}</td>" if num
                       else f"<td>{esc(fmt(value))}</td>")
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def png(data: bytes, alt: str, css_class: str = "plot") -> str:
    return (f"<img class='{css_class}' alt='{esc(alt)}' "
            f"src='data:image/png;base64,{base64.b64encode(data).decode('ascii')}'>")


def png_b64(data: str, alt: str, css_class: str = "") -> str:
    return f"<img class='{css_class}' alt='{esc(alt)}' src='data:image/png;base64,{data}'>"


def figure(data: bytes, caption: str) -> str:
    return f"<figure>{png(data, caption)}<figcaption>{esc(caption)}</figcaption></figure>"


def page(title: str, body: Iterable[str]) -> str:
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>{esc(title)}</title><style>{CSS}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")
