"""The evaluation as one self-contained HTML page a team can post in its chat.

Three matplotlib plots (drawn off screen with the Agg back end, embedded as PNG data), the
summary table and the comparisons in words. Names come from design files, which may come from
strangers: the page is rendered by Jinja2 with autoescaping, so a name cannot inject markup.
"""

from __future__ import annotations

import base64
import io

from fsc.evaluate.report import Report

PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>fsc eval: {{ title }}</title>
<style>
body { font-family: sans-serif; max-width: 60em; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.verdict { font-size: 1.1em; margin: 0.5em 0; }
img { max-width: 100%; }
</style></head><body>
<h1>{{ title }}</h1>
<p>{{ setup }}</p>
{% for line in verdicts %}<p class="verdict">{{ line }}</p>
{% endfor %}
<table><tr><th>design</th><th>episodes</th><th>goals for</th><th>goals against</th>
<th>win / draw / loss</th><th>first touch</th></tr>
{% for s in summaries %}<tr><td>{{ s.name }}</td><td>{{ s.episodes }}</td>
<td>{{ "%.2f"|format(s.goals_for) }}</td><td>{{ "%.2f"|format(s.goals_against) }}</td>
<td>{{ s.wins }} / {{ s.draws }} / {{ s.losses }}</td>
<td>{% if s.first_touch is none %}never{% else %}{{ "%.2f"|format(s.first_touch) }} s
({{ s.touched }}/{{ s.episodes }}){% endif %}</td></tr>
{% endfor %}</table>
{% for name, png in plots %}<h2>{{ name }}</h2>
<img alt="{{ name }}" src="data:image/png;base64,{{ png }}">
{% endfor %}
</body></html>
"""


def _plain(text: str) -> str:
    """A name as matplotlib draws it literally (``$...$`` would be typeset as maths)."""
    return text.replace("$", r"\$")


def _png(figure) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100, bbox_inches="tight")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def plots(report: Report) -> list[tuple[str, str]]:
    """(title, base64 PNG) of each plot."""
    from matplotlib.figure import Figure

    names = [_plain(s.name) for s in report.summaries]
    found = []
    figure = Figure(figsize=(6, 3.2))
    ax = figure.subplots()
    positions = range(len(names))
    ax.bar([p - 0.2 for p in positions], [s.goals_for for s in report.summaries], 0.4,
           label="for", color="#2e7d32")
    ax.bar([p + 0.2 for p in positions], [s.goals_against for s in report.summaries], 0.4,
           label="against", color="#c62828")
    ax.set_xticks(list(positions), names)
    ax.set_ylabel("goals per game")
    ax.legend()
    found.append(("Goals per game", _png(figure)))

    goals = [c for c in report.comparisons if c.metric == "goals_for"]
    if goals:
        figure = Figure(figsize=(6, 3.2))
        ax = figure.subplots()
        for c in goals:
            low, high = min(c.differences), max(c.differences)
            bins = [x - 0.5 for x in range(int(low), int(high) + 2)]
            ax.hist(c.differences, bins=bins, alpha=0.6,
                    label=_plain(f"{c.other} − {c.baseline}"))
            ax.axvline(c.mean, color="black")
            ax.axvspan(c.low, c.high, color="grey", alpha=0.25)
        ax.set_xlabel("goals for, paired difference per episode (line: mean, band: 95 % CI)")
        ax.set_ylabel("episodes")
        ax.legend()
        found.append(("Paired difference in goals", _png(figure)))

    states = []
    for s in report.summaries:
        states += [name for name in s.time_in_state if name not in states]
    if states:
        figure = Figure(figsize=(6, 1.0 + 0.5 * len(names)))
        ax = figure.subplots()
        left = [0.0] * len(names)
        for state in states:
            widths = [s.time_in_state.get(state, 0.0) for s in report.summaries]
            ax.barh(names, widths, left=left, label=_plain(state))
            left = [a + b for a, b in zip(left, widths, strict=True)]
        ax.set_xlabel("seconds per episode in each state")
        ax.legend(fontsize="small", ncols=3, loc="upper center", bbox_to_anchor=(0.5, -0.35))
        found.append(("Time per state", _png(figure)))
    return found


def html_report(report: Report) -> bytes:
    from jinja2 import Environment

    names = " vs ".join(s.name for s in report.summaries)
    setup = (f"{report.sim}: {len(report.seeds)} seeds x {len(report.opponents)} opponent(s) "
             f"({', '.join(report.opponents)}), {report.steps} steps per episode")
    page = Environment(autoescape=True).from_string(PAGE).render(
        title=names, setup=setup, verdicts=report.verdicts(), summaries=report.summaries,
        plots=plots(report))
    return page.encode("utf-8")
