"""The report in text, JSON, CSV and HTML, from hand-made outcomes (no simulator needed)."""

from __future__ import annotations

import csv
import io
import json

from fsc.evaluate.episodes import Outcome
from fsc.evaluate.html import html_report
from fsc.evaluate.report import Entry, Report


def entries():
    a = [Outcome("ha", s, "still", 100, "soccer", g, 0, 2.0, {"Search": 60, "Kick": 40})
         for s, g in enumerate([0, 1, 0, 0])]
    b = [Outcome("hb", s, "still", 100, "soccer", g, 1, None, {"Search": 100})
         for s, g in reversed(list(enumerate([2, 1, 3, 2])))]  # arrived in another order
    return [Entry("Paper", "a.fsc", "ha", a), Entry("<b>Better</b>", "b.fsc", "hb", b)]


def report():
    return Report.build("soccer", 100, [0, 1, 2, 3], ["still"], entries())


def test_episodes_are_ordered_by_seed_whatever_order_they_came_in():
    assert [o.seed for o in report().entries[1].outcomes] == [0, 1, 2, 3]


def test_text_has_the_table_time_per_state_and_the_verdicts():
    text = report().text()
    [paper] = [line for line in text.splitlines() if line.startswith("│ Paper")]
    assert [cell.strip() for cell in paper.split("│")[1:-1]] == [
        "Paper", "4", "0.25", "0.00", "1/3/0", "2.00 s (4/4)"]
    assert "time per state, Paper: Search 1.5 s, Kick 1.0 s" in text
    assert "<b>Better</b> scores 1.75 more goals per game than Paper (95 % CI" in text


def test_json_has_summaries_comparisons_and_every_episode():
    data = json.loads(json.dumps(report().to_json_dict()))
    assert [d["name"] for d in data["designs"]] == ["Paper", "<b>Better</b>"]
    assert data["designs"][0]["wins"] == 1 and data["designs"][1]["losses"] == 0
    goals = next(c for c in data["comparisons"] if c["metric"] == "goals_for")
    assert goals["mean"] == 1.75 and goals["pairs"] == 4
    assert len(data["episodes"]) == 8


def test_csv_has_one_row_an_episode_with_steps_per_state():
    rows = list(csv.DictReader(io.StringIO(report().csv_text())))
    assert len(rows) == 8
    assert rows[0]["design"] == "Paper" and rows[0]["steps:Kick"] == "40"
    assert rows[4]["result"] == "win" and rows[4]["first_touch"] == ""


def test_html_report_embeds_three_plots_and_escapes_names():
    page = html_report(report()).decode("utf-8")
    assert page.count('src="data:image/png;base64,') == 3
    assert "<b>Better</b>" not in page and "&lt;b&gt;Better&lt;/b&gt;" in page
    assert "more goals per game than Paper" in page
