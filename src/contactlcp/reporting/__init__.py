"""The HTML report of a contact analysis (issue 14): one self-contained file, figures
embedded, that reads on a phone and prints on A4.

``contactlcp.report(result, "report.html")`` (or ``contactlcp solve MODEL --report``)
writes the model (bodies, materials, load cases with their resultants, supports with
their reactions, interfaces with their friction and pair counts), the algorithm, status
and steps, every check with its limit, the resultants of loads, reactions and contact
forces, per-interface tables, the figures, the mechanism, the events, the warnings and
notes, the time and memory of every phase, and the version. For a load history
(:class:`~contactlcp.stages.HistoryResult`): the stages with their end states and every
event, and the final state in full.

The page is built with the standard library (no template engine, no script, no external
file): :mod:`~contactlcp.reporting.page` (escaping, tables, the style sheet),
:mod:`~contactlcp.reporting.model`, :mod:`~contactlcp.reporting.state` and
:mod:`~contactlcp.reporting.document`. Nothing here prints.
"""

from __future__ import annotations

from pathlib import Path

from contactlcp.reporting.document import Context, history_document, result_document

__all__ = ["report", "report_html"]


def _describe(model):
    """``(interfaces, title, units, source)`` from what the caller has: a
    :class:`~contactlcp.io.ModelFile` (all four), a :class:`~contactlcp.ContactModel` or
    :class:`~contactlcp.PreparedModel` (the interfaces), a ``fem.Model`` or None
    (nothing: the report reads the model from the result)."""
    if model is None:
        return None, None, None, None
    cm = getattr(model, "contact_model", model)
    interfaces = getattr(cm, "interfaces", None)
    source = getattr(model, "source", None)
    return (list(interfaces) if interfaces else None, getattr(model, "title", None) or None,
            getattr(model, "units", None), str(source) if source is not None else None)


def report_html(result, model=None, units=None, title=None, *, source=None, date=None,
                figures=True, seconds: float | None = None, stress_unit="auto") -> str:
    """The report of ``result`` (a :class:`~contactlcp.analysis.ContactResult` or a
    :class:`~contactlcp.stages.HistoryResult`) as one HTML document.

    ``model``: what was solved, for the interfaces as given and, from a model file, its
    title, ``[units]`` and path (the bodies, loads and supports come from the result).
    ``units`` a ``[units]`` table (``{"force": "N", "length": "m", "stress": "Pa"}``;
    labels only: without one the report says "consistent units"), ``title`` the heading,
    ``source`` the model file's path; each overrides what ``model`` says. ``date`` (ISO
    text, default today); ``figures``: True draws them (those of
    ``contactlcp.post.save_figures``, or ``save_history_figures``), False leaves them
    out, a list of PNG files embeds those; ``seconds`` the total time of the run;
    ``stress_unit`` the unit of the contact stresses in the tables and the figures drawn
    (as ``contactlcp solve --stress-unit``: "auto" shows MPa or kPa for a model in Pa,
    None the model's own unit, a name such as "MPa", or a pair (name, factor))."""
    interfaces, m_title, m_units, m_source = _describe(model)
    ctx = Context(title=title if title is not None else m_title,
                  source=source if source is not None else m_source,
                  units=(units if units is not None else m_units if m_units
                         else getattr(result, "units", None)), interfaces=interfaces,
                  date=date, figures=figures, seconds=seconds, stress_unit=stress_unit)
    if hasattr(result, "stages"):
        return history_document(result, ctx)
    return result_document(result, ctx)


def report(result, path, model=None, units=None, title=None, **options) -> Path:
    """Write the report of ``result`` to ``path`` (HTML, UTF-8; see
    :func:`report_html` for the arguments). Returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)     # as write_results and save_figures
    path.write_text(report_html(result, model, units, title, **options), encoding="utf-8")
    return path
