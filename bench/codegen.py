"""Generated C++ step against a hand-written switch-case controller, and generation time.

Run: ``.venv/bin/python bench/codegen.py [--quick]``

For the same machines (a 3-state striker and a random 1,000-state machine, each state with one
action and two or three conditional transitions), two controllers are compiled into ONE program
with ``g++ -std=c++17 -O2`` and timed side by side on the same inputs:

* ``generated``: fsc's C++ target as it is: final state/transition classes extending
  ``fsc::State`` / ``fsc::Transition``, a controller extending ``fsc::Controller``, static
  dispatch (a switch over the active leaf calling the classes' static members);
* ``hand switch``: what a programmer would type: one ``switch (state)`` whose cases run the
  action and test the conditions with ``if (...) { state = N; }``, written by this script with
  plain string formatting from the same transitions and the same condition text;
* for scale, ``plain virtual classes``: the straightforward object-oriented design (virtual
  State/Transition classes, one virtual call per state and per condition), the design the
  issue measured at 2.2x and 3.8x the switch.

Actions are the same inline functions for both (they count calls into the robot), so neither
side pays an opaque call. Each step first copies the next input (from a precomputed table of
4,096) into the robot; that loop cost is measured alone and included in both figures. Before
timing, all three controllers must produce the same state sequence. ns/step is the best of several
repeats. Finally: the time to generate (render and write) the C++ and Python code of a
10,000-state machine.
"""

from __future__ import annotations

import argparse
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fsc.codegen import generate
from fsc.conditions import ConditionContext, analyse_condition, to_cpp
from fsc.model import Action, Machine, State, Transition
from fsc.platform.profile import parse_profile

PROFILE = parse_profile("""
name = "bench"
description = "fields the bench machines read"
[robot]
x = { type = "int" }
y = { type = "float" }
b = { type = "bool" }
ticks = { type = "int" }
[actions]
Act0 = "count"
Act1 = "count"
Act2 = "count"
""")


def striker() -> Machine:
    return Machine(name="Striker", states=[
        State("Search", actions=[Action("Act0")],
              transitions=[Transition("Seen", "Approach", "robot.b && robot.x % 3 != 0")]),
        State("Approach", actions=[Action("Act1")], transitions=[
            Transition("Lost", "Search", "!robot.b"),
            Transition("Close", "Kick", "robot.y < 0.25")]),
        State("Kick", actions=[Action("Act2")],
              transitions=[Transition("Done", "Search", "robot.x % 2 == 0 || robot.y > 0.8")]),
    ])


def big(n: int, seed: int = 1) -> Machine:
    rng = random.Random(seed)
    states = []
    for i in range(n):
        transitions = []
        for k in range(rng.randint(2, 3)):
            cond = rng.choice([f"robot.x == {rng.randrange(16)}",
                               f"robot.b && robot.y < {rng.randrange(1, 10000) / 10000}",
                               f"robot.x % {rng.randint(2, 7)} == 1 && !robot.b"])
            transitions.append(Transition(f"T{i}_{k}", f"S{rng.randrange(n)}", cond))
        states.append(State(f"S{i}", actions=[Action(f"Act{i % 3}")], transitions=transitions))
    return Machine(name=f"Big{n}", states=states)


def hand_switch(machine: Machine, ns: str) -> str:
    """The baseline a programmer would type: one switch, conditions inline."""
    context = ConditionContext.for_design(machine, PROFILE)
    index = {s.id: i for i, s in enumerate(machine.states)}
    lines = [f"namespace {ns} {{", "struct Hand {", "  int state = 0;",
             "  int step(Robot& robot) {", "    switch (state) {"]
    for s in machine.states:
        lines.append(f"      case {index[s.id]}:")
        for a in s.actions:
            lines.append(f"        actions::{a.id}(robot);")
        for k, t in enumerate(s.transitions):
            cond = to_cpp(analyse_condition(t.cond, context=context).expr, context)
            lines.append(f"        if ({cond}) {{ state = {index[t.target]}; return {k}; }}")
        lines.append("        return -1;")
    lines += ["    }", "    return -1;", "  }", "};", f"}}  // namespace {ns}"]
    return "\n".join(lines) + "\n"


DRIVER = r"""
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <random>

// One timed run of n steps; the barrier makes every step read its inputs from memory, as a
// controller fed by sensors does (otherwise the compiler could keep them in registers).
template <class Step, class Robot>
double time_loop(Step&& step, long n, Robot& robot, const Input* in) {
  auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    const Input& v = in[i & 4095];
    robot.x = v.x; robot.y = v.y; robot.b = v.b;
    asm volatile("" : : "g"(&robot) : "memory");
    step(robot);
  }
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
}
"""


def plain_virtual(machine: Machine, ns: str) -> str:
    """For scale only: the plain object-oriented design the issue measured (virtual State and
    Transition classes, each state with its list of transitions, a virtual call per state and
    per condition). Objects are static, so the timing holds no allocation."""
    context = ConditionContext.for_design(machine, PROFILE)
    index = {s.id: i for i, s in enumerate(machine.states)}
    lines = [f"namespace {ns}::virt {{",
             "struct VTransition { virtual bool condition(const Robot& robot) const = 0; };",
             "struct VState { virtual void actions(Robot& robot) const = 0; };",
             "struct Out { const VTransition* t; int target; };"]
    for s in machine.states:
        calls = " ".join(f"actions::{a.id}(robot);" for a in s.actions)
        lines.append(f"struct {s.id}_c final : VState {{ void actions(Robot& robot) const "
                     f"override {{ {calls} }} }}; const {s.id}_c {s.id}{{}};")
        for t in s.transitions:
            cond = to_cpp(analyse_condition(t.cond, context=context).expr, context)
            lines.append(f"struct {t.id}_c final : VTransition {{ bool condition(const Robot& "
                         f"robot) const override {{ return {cond}; }} }};")
            lines.append(f"const {t.id}_c {t.id}{{}};")
        outs = ", ".join(f"{{&{t.id}, {index[t.target]}}}" for t in s.transitions)
        lines.append(f"const Out out_{s.id}[] = {{{outs}, {{nullptr, 0}}}};")
    states = ", ".join(f"{{&{s.id}, out_{s.id}}}" for s in machine.states)
    lines += ["struct Entry { const VState* s; const Out* out; };",
              f"const Entry table[] = {{{states}}};",
              "struct Machine {", "  int state = 0;",
              "  int step(Robot& robot) {", "    const Entry& e = table[state];",
              "    e.s->actions(robot);",
              "    for (int k = 0; e.out[k].t != nullptr; ++k) {",
              "      if (e.out[k].t->condition(robot)) { state = e.out[k].target; return k; }",
              "    }", "    return -1;", "  }", "};", f"}}  // namespace {ns}::virt"]
    return "\n".join(lines) + "\n"


def bench_source(cases: list[tuple[str, Machine, int]], repeats: int) -> str:
    parts = ["#include <cstdint>\n"
             "struct Input { std::int64_t x; double y; bool b; };\n"]
    for ns, _machine, _ in cases:
        parts.append(f'#include "{ns}/controller.hpp"\n')
        parts.append(f"namespace {ns}::actions {{\n" + "".join(
            f"void Act{k}(Robot& robot) {{ robot.ticks += {k + 1}; }}\n" for k in range(3))
            + "}\n")
    parts.append(DRIVER)
    for ns, machine, _ in cases:
        parts.append(hand_switch(machine, ns))
        parts.append(plain_virtual(machine, ns))
    parts.append("int main() {\n  static Input in[4096];\n  std::mt19937_64 rng(42);\n"
                 "  for (auto& v : in) { v.x = static_cast<std::int64_t>(rng() % 16); "
                 "v.y = (rng() % 1000) / 1000.0; v.b = rng() % 2; }\n")
    for ns, machine, n in cases:
        cls = machine.name
        parts.append(f"""  {{
    {ns}::Robot r1{{}}, r2{{}}, r3{{}}, r4{{}};
    {ns}::{cls} gen(r1);
    {ns}::Hand hand;
    {ns}::virt::Machine virt;
    for (long i = 0; i < 100000; ++i) {{  // same state sequence before timing
      const Input& v = in[i & 4095];
      r1.x = r2.x = r4.x = v.x; r1.y = r2.y = r4.y = v.y; r1.b = r2.b = r4.b = v.b;
      gen.step(); hand.step(r2); virt.step(r4);
      if (gen.leaf() != hand.state || virt.state != hand.state) {{
        std::printf("MISMATCH {ns} at %ld\\n", i);
        return 1;
      }}
    }}
    const long n = {n};
    double loop = 1e30, g = 1e30, h = 1e30, vi = 1e30;
    for (int rep = 0; rep < {repeats}; ++rep) {{  // interleaved: load changes hit both alike
      loop = std::min(loop, time_loop([](auto& r) {{ (void)r; }}, n, r3, in));
      g = std::min(g, time_loop([&](auto& r) {{ (void)r; gen.step(); }}, n, r1, in));
      h = std::min(h, time_loop([&](auto& r) {{ hand.step(r); }}, n, r2, in));
      vi = std::min(vi, time_loop([&](auto& r) {{ virt.step(r); }}, n, r4, in));
    }}
    std::printf("%-9s %5zu states | generated %6.2f ns/step | hand switch %6.2f ns/step | "
                "generated/hand %.2fx | (plain virtual classes %6.2f ns, %.2fx; input loop "
                "alone %.2f ns) [%lld]\\n", "{cls}", (size_t){len(machine.states)}, g, h, g / h,
                vi, vi / h, loop, (long long)(r1.ticks + r2.ticks + r3.ticks + r4.ticks) % 10);
  }}
""")
    parts.append("  return 0;\n}\n")
    return "".join(parts)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    parser.add_argument("--keep", metavar="DIR", help="work in DIR and keep the sources")
    args = parser.parse_args()
    steps = 1_000_000 if args.quick else 4_000_000
    repeats = 5 if args.quick else 25
    cases = [("small", striker(), steps), ("large", big(1000), steps)]
    with tempfile.TemporaryDirectory(prefix="fsc-bench-") as tmp:
        work = Path(args.keep or tmp)
        for ns, machine, _ in cases:
            generate(machine, "cpp", work / ns, profile=PROFILE, namespace=ns)
        (work / "bench.cpp").write_text(bench_source(cases, repeats), encoding="utf-8")
        t0 = time.perf_counter()
        subprocess.run(["g++", "-std=c++17", "-O2", "-Wall", "-Wextra", "-Werror", "-o",
                        "bench", "bench.cpp"], cwd=work, check=True)
        print(f"compiled both controllers for both machines in {time.perf_counter() - t0:.1f} s"
              " (g++ -std=c++17 -O2)")
        done = subprocess.run([str(work / "bench")], capture_output=True, text=True)
        print(done.stdout, end="")
        if done.returncode != 0:
            print(done.stderr, file=sys.stderr)
            return 1

        huge = big(10_000, seed=3)
        for target in ("cpp", "python"):
            t0 = time.perf_counter()
            result = generate(huge, target, work / f"huge-{target}", profile=PROFILE)
            seconds = time.perf_counter() - t0
            size = sum(p.stat().st_size for p in result.files)
            transitions = sum(len(s.transitions) for s in huge.states)
            print(f"generated {target:6} for 10,000 states ({transitions:,} transitions) in "
                  f"{seconds:.2f} s, {size / 1e6:.1f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
