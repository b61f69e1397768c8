"""The page of the HTML report: escaping, numbers, tables, sections, and the one
self-contained document with its inline style sheet (no scripts, no external files).

Every piece of text that reaches the page goes through :func:`esc` unless it is an
:class:`Html` fragment built here: a title with ``<script>`` in it is shown as text.
The layout is one column that reads on a phone (wide tables scroll sideways inside their
own box, figures shrink to the width), on a desktop (a column at most 64 rem wide) and
on paper
(``@media print``: A4, no navigation, tables wrap instead of scrolling, no page break
inside a figure or a table row).
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass

import numpy as np

from contactlcp.io.outputs import GENERATOR

__all__ = ["Html", "Cell", "esc", "num", "table", "section", "facts", "paragraph", "items",
           "page", "STYLE"]


class Html(str):
    """A fragment of HTML that is inserted as it is (every other value is escaped)."""


def esc(value) -> Html:
    """``value`` as text on the page (``<``, ``>``, ``&`` and quotes escaped)."""
    if isinstance(value, Html):
        return value
    return Html(html.escape(str(value), quote=True))


def num(value, fmt: str = ".6g") -> str:
    """A number as shown in the tables: ``format(value, fmt)``; an empty value, NaN or
    infinity as an en dash (a value that does not exist, as an empty CSV cell)."""
    if value is None:
        return "–"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    v = float(value)
    if not math.isfinite(v):
        return "–"
    return format(v, fmt)


@dataclass(frozen=True)
class Cell:
    """A table cell with a class (``n`` right-aligned numbers, ``ok``, ``bad``, ``info``)."""

    text: object
    cls: str = ""
    #: the format of a number (:func:`num`)
    fmt: str = ".6g"


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))


def _cell(tag: str, value) -> str:
    """A cell; a number is shown with :func:`num` and carries its exact value in
    ``data-value`` (``repr``: what reads back to the same float), for a reader that
    wants more digits than are shown."""
    fmt = ".6g"
    if isinstance(value, Cell):
        cls, value, fmt = value.cls, value.text, value.fmt
    else:
        cls = "n" if _is_number(value) else ""
    attr = f' class="{cls}"' if cls else ""
    if _is_number(value):
        if math.isfinite(float(value)):
            attr += f' data-value="{float(value)!r}"'
        value = num(value, fmt)
    elif value is None:
        value = "–"
    return f"<{tag}{attr}>{esc(value)}</{tag}>"


def table(head, rows, caption: str | None = None, cls: str = "") -> Html:
    """A table in a box that scrolls sideways when it is wider than the page. ``head``
    the column titles (a :class:`Cell` for a right-aligned one), ``rows`` lists of
    values: numbers are formatted with :func:`num` and right-aligned, None is an en
    dash, text is escaped."""
    rows = list(rows)
    out = [f'<div class="scroll"><table{f" class={chr(34)}{cls}{chr(34)}" if cls else ""}>']
    if caption:
        out.append(f"<caption>{esc(caption)}</caption>")
    out.append("<thead><tr>" + "".join(_cell("th", h) for h in head) + "</tr></thead>")
    out.append("<tbody>")
    for r in rows:
        out.append("<tr>" + "".join(_cell("td", v) for v in r) + "</tr>")
    out.append("</tbody></table></div>")
    return Html("".join(out))


def facts(items) -> Html:
    """A definition list of ``(label, value)`` pairs (values escaped unless
    :class:`Html`); pairs whose value is None are left out."""
    body = "".join(f"<dt>{esc(k)}</dt><dd>{esc(v)}</dd>" for k, v in items if v is not None)
    return Html(f'<dl class="facts">{body}</dl>')


def section(ident: str, heading: str, *parts) -> Html:
    """``<section id=ident>`` with an ``<h2>`` and the parts (fragments, or text that
    becomes a paragraph); empty parts are left out."""
    body = "".join(p if isinstance(p, Html) else f"<p>{esc(p)}</p>" for p in parts if p)
    return Html(f'<section id="{esc(ident)}"><h2>{esc(heading)}</h2>{body}</section>')


def paragraph(text, cls: str = "") -> Html:
    return Html(f'<p{f" class={chr(34)}{cls}{chr(34)}" if cls else ""}>{esc(text)}</p>')


def items(values, cls: str = "") -> Html:
    """A bulleted list of texts (escaped)."""
    body = "".join(f"<li>{esc(v)}</li>" for v in values)
    return Html(f'<ul{f" class={chr(34)}{cls}{chr(34)}" if cls else ""}>{body}</ul>')


STYLE = """
:root{--fg:#1c2127;--muted:#57606a;--line:#d0d7de;--head:#f3f5f7;--ok:#1a7f37;
--bad:#c4242d;--warn:#8a5a00;--ok-bg:#eefbf1;--bad-bg:#fff1f1;--warn-bg:#fff7e0}
*{box-sizing:border-box}
html{-webkit-text-size-adjust:100%;text-size-adjust:100%}
body{margin:0;background:#fff;color:var(--fg);
font:15px/1.45 Arial,"Liberation Sans",Helvetica,sans-serif}
main{max-width:64rem;margin:0 auto;padding:1rem 1.2rem 2rem}
header h1{font-size:1.55rem;line-height:1.2;margin:.3rem 0 .4rem}
h2{font-size:1.2rem;margin:1.8rem 0 .6rem;padding-bottom:.2rem;border-bottom:1px solid var(--line)}
h3{font-size:1rem;margin:1.2rem 0 .4rem}
p,dd,li{overflow-wrap:anywhere}
.meta{color:var(--muted);font-size:.9rem;margin:.2rem 0}
nav.toc{display:flex;flex-wrap:wrap;gap:.2rem .9rem;font-size:.9rem;margin:.8rem 0}
nav.toc a{color:#0b5cad;text-decoration:none;white-space:nowrap}
.verdict{border-left:6px solid var(--line);padding:.5rem .9rem;margin:1rem 0;background:var(--head)}
.verdict p{margin:.3rem 0}
.verdict .status{font-weight:700;text-transform:uppercase;letter-spacing:.03em}
.status-solved,.status-limit{border-color:var(--ok);background:var(--ok-bg)}
.status-solved .status,.status-limit .status{color:var(--ok)}
.status-mechanism,.status-no_limit{border-color:var(--warn);background:var(--warn-bg)}
.status-mechanism .status,.status-no_limit .status{color:var(--warn)}
.status-failed,.status-max_steps{border-color:var(--bad);background:var(--bad-bg)}
.status-failed .status,.status-max_steps .status{color:var(--bad)}
dl.facts{display:grid;grid-template-columns:max-content minmax(0,1fr);gap:.15rem 1.2rem;margin:.5rem 0}
dl.facts dt{color:var(--muted)}
dl.facts dd{margin:0}
.scroll{overflow-x:auto;max-width:100%;margin:.4rem 0 1rem;-webkit-overflow-scrolling:touch}
table{border-collapse:collapse;font-size:.87rem;font-variant-numeric:tabular-nums}
caption{text-align:left;color:var(--muted);font-size:.85rem;padding:.2rem 0}
th,td{padding:.22rem .6rem;border-bottom:1px solid var(--line);text-align:left;vertical-align:top}
th{background:var(--head);font-weight:700;vertical-align:bottom}
td.n,th.n{text-align:right}
td.n{white-space:nowrap}
td.ok{color:var(--ok);font-weight:700}
td.bad{color:var(--bad);font-weight:700}
td.info{color:var(--muted)}
ul.warnings{border-left:6px solid var(--warn);background:var(--warn-bg);margin:.5rem 0;
padding:.5rem .9rem .5rem 2rem}
ul.notes{color:var(--fg)}
figure{margin:1rem 0 1.4rem}
figure img{display:block;max-width:100%;height:auto;border:1px solid var(--line)}
figcaption{color:var(--muted);font-size:.85rem;margin-top:.3rem}
footer{margin-top:2.5rem;padding-top:.5rem;border-top:1px solid var(--line);color:var(--muted);
font-size:.85rem}
@media (max-width:40rem){
body{font-size:14px}
main{padding:.6rem .7rem 1.5rem}
header h1{font-size:1.3rem}
dl.facts{grid-template-columns:minmax(0,1fr)}
dl.facts dd{margin:0 0 .35rem}
}
@media print{
@page{size:A4;margin:14mm 12mm}
body{font-size:9.5pt}
main{max-width:none;padding:0}
nav.toc{display:none}
.scroll{overflow:visible}
table{font-size:8pt}
th,td{padding:.15rem .3rem}
tr,figure,.verdict,ul.warnings{break-inside:avoid}
h2,h3{break-after:avoid}
h2{margin-top:1.2rem}
figure img{max-height:23cm;width:auto}
a{color:inherit;text-decoration:none}
}
"""


def page(title: str, parts, toc=(), lang: str = "en") -> str:
    """The whole document: ``<head>`` with the style sheet, a ``<main>`` with the parts
    (:class:`Html` fragments) and, when ``toc`` gives ``(id, heading)`` pairs, the
    navigation to them."""
    nav = ""
    if toc:
        nav = ('<nav class="toc">' + "".join(f'<a href="#{esc(i)}">{esc(h)}</a>'
                                             for i, h in toc) + "</nav>")
    body = "".join(parts)
    if nav:
        # after the header, before the first section
        head, sep, rest = body.partition("</header>")
        body = head + sep + nav + rest if sep else nav + body
    return ("<!DOCTYPE html>\n"
            f'<html lang="{esc(lang)}"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f'<meta name="generator" content="{GENERATOR}">'
            f"<title>{esc(title)}</title><style>{STYLE}</style></head>"
            f"<body><main>{body}</main></body></html>\n")
