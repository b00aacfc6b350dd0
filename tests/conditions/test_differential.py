"""The back ends agree: direct evaluation, the Python translation (executed) and the C++
translation (compiled once with g++ for every expression) give the same value for the same
condition and robot: 1,000 distinct Hypothesis-generated conditions with Hypothesis robots, plus
more random robots and deeper random conditions, about 1,800 pairs, all in one g++ program."""

from __future__ import annotations

import random
import shutil
import subprocess

import pytest
from hypothesis import HealthCheck, assume, given, settings

from fsc.conditions import (
    ConditionContext,
    analyse_condition,
    compile_condition,
    evaluate,
    parse_condition,
    to_cpp,
)
from helpers.conditions import (
    CONSTANTS,
    FIELDS,
    generated,
    random_condition,
    random_robot,
    robot_object,
    robots,
)

CONTEXT = ConditionContext.typed(FIELDS, CONSTANTS)
N_EXAMPLES = 1000


def _cpp_struct(fields: dict[str, str]) -> str:
    """A C++ Robot struct with nested members for dotted fields."""
    tree: dict = {}
    for name, t in fields.items():
        node = tree
        *groups, last = name.split(".")
        for g in groups:
            node = node.setdefault(g, {})
        node[last] = t

    ctype = {"bool": "bool", "int": "std::int64_t", "float": "double"}

    def members(node: dict, indent: str) -> str:
        out = []
        for key, value in node.items():
            if isinstance(value, dict):
                out.append(f"{indent}struct {{\n{members(value, indent + '  ')}{indent}}} {key};\n")
            else:
                out.append(f"{indent}{ctype[value]} {key}{{}};\n")
        return "".join(out)

    return "struct Robot {\n" + members(tree, "  ") + "};\n"


def _cpp_program(exprs: list[str]) -> str:
    names = sorted(FIELDS)
    reads = []
    for name in names:
        member = "robot." + name
        if FIELDS[name] == "bool":
            reads.append(f"    {member} = std::strtoll(next(), nullptr, 10) != 0;")
        elif FIELDS[name] == "int":
            reads.append(f"    {member} = std::strtoll(next(), nullptr, 10);")
        else:
            reads.append(f"    {member} = std::strtod(next(), nullptr);")
    functions = "".join(
        f"static bool c{i}(const Robot& robot) {{ (void)robot; return {e}; }}\n"
        for i, e in enumerate(exprs))
    table = ", ".join(f"c{i}" for i in range(len(exprs)))
    return f"""#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
{_cpp_struct(FIELDS)}
{functions}
static bool (*const conditions[])(const Robot&) = {{{table}}};
int main() {{
  std::string token;
  auto next = [&]() {{ std::cin >> token; return token.c_str(); }};
  long index;
  while (std::cin >> index) {{
    Robot robot;
{chr(10).join(reads)}
    std::cout << (conditions[index](robot) ? 1 : 0) << '\\n';
  }}
  return 0;
}}
"""


def _robot_line(index: int, values: dict) -> str:
    parts = [str(index)]
    for name in sorted(FIELDS):
        v = values[name]
        parts.append(str(int(v)) if isinstance(v, bool | int) else repr(float(v)))
    return " ".join(parts)


def _python_and_evaluate(text: str, values: dict) -> bool:
    """Check, translate, run; assert the Python translation agrees with evaluate()."""
    analysis = analyse_condition(text, context=CONTEXT)
    assert analysis.ok, (text, analysis.errors)
    expected = evaluate(analysis.expr, values, CONTEXT)
    compiled = compile_condition(analysis.expr, CONTEXT)(robot_object(values))
    assert type(compiled) is bool and type(expected) is bool
    assert compiled == expected, text
    return expected


def _collect_hypothesis_examples() -> list[tuple[str, dict, bool]]:
    """N_EXAMPLES distinct Hypothesis conditions, each with a Hypothesis robot, checked in
    Python on the way (so a disagreement there shrinks to a small example)."""
    found: list[tuple[str, dict, bool]] = []
    seen: set[str] = set()

    @settings(max_examples=N_EXAMPLES, database=None, derandomize=True, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(generated(FIELDS, CONSTANTS, max_depth=4), robots(FIELDS))
    def check(example, values):
        assume(example.text not in seen)  # Hypothesis repeats small trees; count distinct
        seen.add(example.text)
        found.append((example.text, values, _python_and_evaluate(example.text, values)))

    check()
    return found


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is not installed")
def test_python_cpp_and_evaluate_agree(tmp_path):
    examples = _collect_hypothesis_examples()
    assert len({text for text, _, _ in examples}) == N_EXAMPLES
    # More robots for some conditions, and some deeper plain-random conditions.
    rng = random.Random(20260)
    for text in [t for t, _, _ in examples[:300]] + [
            random_condition(rng, FIELDS, CONSTANTS, max_depth=6) for _ in range(100)]:
        for _ in range(2):
            values = random_robot(rng, FIELDS)
            examples.append((text, values, _python_and_evaluate(text, values)))
    texts = sorted({text for text, _, _ in examples})
    index = {text: i for i, text in enumerate(texts)}
    exprs = [to_cpp(parse_condition(t), CONTEXT) for t in texts]
    source = tmp_path / "conditions.cpp"
    source.write_text(_cpp_program(exprs))
    binary = tmp_path / "conditions"
    built = subprocess.run(["g++", "-std=c++17", "-Wall", "-Wextra", "-Werror", "-O0",
                            # random trees compare a field with itself (the checker warns:
                            # self-comparison); g++ would refuse that under -Werror
                            "-Wno-tautological-compare", str(source), "-o", str(binary)],
                           capture_output=True, text=True)
    assert built.returncode == 0, built.stderr[:3000]
    stdin = "\n".join(_robot_line(index[t], v) for t, v, _ in examples) + "\n"
    ran = subprocess.run([str(binary)], input=stdin, capture_output=True, text=True,
                         check=True)
    results = ran.stdout.split()
    assert len(results) == len(examples)
    mismatches = [(t, v, want, got) for (t, v, want), got in zip(examples, results, strict=True)
                  if int(want) != int(got)]
    assert not mismatches, mismatches[:5]
    # Both outcomes occur: the comparison is not trivially all-true or all-false.
    assert {"0", "1"} <= set(results)
