"""Generated C++ step against a hand-written switch in the same program, and generation time.

Run: ``.venv/bin/python bench/codegen.py [--quick] [--cpp-target DIR]``

The machines are bench/engine.py's: the paper's striker and synthetic machines of 100 and 1,000
states (one action and five transitions each, mostly false). For each, two controllers are
compiled into ONE program with ``g++ -std=c++17 -O2`` (so both get the same inlining) and timed
side by side on the same inputs:

* ``generated``: fsc's C++ target as it is (``--cpp-target DIR``: another C++ target folder,
  e.g. an older one): final state/transition classes extending ``fsc::State`` /
  ``fsc::Transition``, a controller extending ``fsc::Controller``, a switch over the active
  leaf;
* ``hand switch``: what a programmer would type: one ``switch (state)`` whose cases call the
  action and test the conditions with ``if (...) { state = N; return k; }``, written by this
  script with plain string formatting from the same transitions and the design's condition
  text (C syntax already; the constant written as its value).

Actions are the same inline functions for both (they count calls into the robot). Each step
first copies the next input (from a table of 4,096 rows) into the robot; that loop is timed
alone too and is part of both figures. Before timing, both controllers must give the engine's
state after every one of 4,096 steps (the trace, verified). ns/step is the best of several
interleaved repeats. Finally: the time to generate the C++ and Python code of a 10,000-state
machine.
"""

from __future__ import annotations

import argparse
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from engine import Robot, Spec, inputs, noop, striker, synthetic, to_machine
from fsc.codegen import generate
from fsc.engine import Engine
from fsc.model import Action, Machine, Param, State, Transition
from fsc.platform.profile import parse_profile

ROWS = 4096


def profile_for(specs: list[Spec]):
    """A platform typing every field the machines read, with every action they run."""
    actions = sorted({a for spec in specs for a in spec.actions})
    text = ['name = "bench"', 'description = "fields the bench machines read"', "[robot]",
            'ballknown = { type = "bool" }', 'ball.distance = { type = "float" }',
            'a = { type = "float" }', 'b = { type = "float" }', 'c = { type = "float" }',
            'k = { type = "int" }', 'ticks = { type = "int" }', "[constants]",
            'threshold = { type = "float", value = 0.3 }', "[actions]"]
    text += [f'{a} = "count"' for a in actions]
    return parse_profile("\n".join(text) + "\n")


def hand_switch(spec: Spec, ns: str) -> str:
    """The baseline a programmer would type: one switch, conditions inline."""
    lines = [f"namespace {ns} {{", "struct Hand {", "  int state = 0;",
             "  int step(Robot& robot) {", "    switch (state) {"]
    for i, rows in enumerate(spec.transitions):
        lines.append(f"      case {i}:")
        lines.append(f"        actions::{spec.actions[i]}(robot);")
        for k, (_, cond, _, target) in enumerate(rows):
            for name, value in spec.constants.items():
                cond = cond.replace(name, repr(value))
            lines.append(f"        if ({cond}) {{ state = {target}; return {k}; }}")
        lines.append("        return -1;")
    lines += ["    }", "    return -1;", "  }", "};", f"}}  // namespace {ns}"]
    return "\n".join(lines) + "\n"


def engine_states(spec: Spec, rows: list[tuple]) -> list[int]:
    """The engine's state (index in spec.states) after each step: the reference trace."""
    robot = Robot()
    engine = Engine(to_machine(spec), actions={a: noop for a in spec.actions}, robot=robot)
    index = {s: i for i, s in enumerate(spec.states)}
    out = []
    for row in rows:
        for field, value in zip(spec.fields, row, strict=True):
            obj, name = (robot.ball, "distance") if field == "ball.distance" else (robot, field)
            setattr(obj, name, value)
        engine.step()
        out.append(index[engine.active_state])
    return out


DRIVER = r"""
#include <algorithm>
#include <chrono>
#include <cstdio>

// One timed run of n steps; the barrier makes every step read its inputs and its state from
// memory, as a controller that lives in a robot program and is fed by sensors does (without
// it the compiler could keep a local controller's state in a register across the loop).
template <class Step, class Robot, class Row, class Feed>
double time_loop(Step&& step, long n, Robot& robot, const Row* rows, Feed&& feed,
                 const void* controller) {
  auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    feed(robot, rows[i & 4095]);
    asm volatile("" : : "g"(&robot), "g"(controller) : "memory");
    step(robot);
  }
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
}
"""


def _literal(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value)


def case_source(spec: Spec, ns: str, cls: str, steps: int, repeats: int) -> str:
    rows = inputs(spec, ROWS)
    expected = engine_states(spec, rows)
    members = {"ballknown": "bool", "ball.distance": "double", "a": "double", "b": "double",
               "c": "double", "k": "std::int64_t"}
    fields = [f"{members[f]} f{i};" for i, f in enumerate(spec.fields)]
    feed = " ".join(f"r.{f} = v.f{i};" for i, f in enumerate(spec.fields))
    table = ",\n".join("{" + ", ".join(_literal(v) for v in row) + "}" for row in rows)
    actions = "".join(f"void {a}(Robot& robot) {{ robot.ticks += {i % 3 + 1}; }}\n"
                      for i, a in enumerate(spec.actions))
    return f"""
#include "{ns}/controller.hpp"
namespace {ns}::actions {{
{actions}}}
namespace {ns}::bench {{
struct Row {{ {' '.join(fields)} }};
const Row rows[{ROWS}] = {{
{table}}};
const int expected[{ROWS}] = {{{', '.join(map(str, expected))}}};
}}
{hand_switch(spec, ns)}
int run_{ns}() {{
  using namespace {ns}::bench;
  auto feed = [](auto& r, const Row& v) {{ {feed} }};
  {ns}::Robot r0{{}}, r2{{}}, r3{{}};
  {ns}::{cls} gen(r0);
  {ns}::Robot& r1 = gen.robot();  // its own copy (an older runtime's: r0 itself)
  {ns}::Hand hand;
  for (long i = 0; i < {ROWS}; ++i) {{  // the engine's trace, before timing
    feed(r1, rows[i]);
    feed(r2, rows[i]);
    gen.step();
    hand.step(r2);
    if (gen.leaf() != expected[i] || hand.state != expected[i]) {{
      std::printf("TRACE DIFFERS {ns} at step %ld: engine %d generated %d hand %d\\n", i,
                  expected[i], gen.leaf(), hand.state);
      return 1;
    }}
  }}
  const long n = {steps};
  double loop = 1e30, g = 1e30, h = 1e30;
  for (int rep = 0; rep < {repeats}; ++rep) {{  // interleaved: load changes hit both alike
    loop = std::min(loop, time_loop([](auto& r) {{ (void)r; }}, n, r3, rows, feed, nullptr));
    g = std::min(g, time_loop([&](auto& r) {{ (void)r; gen.step(); }}, n, r1, rows, feed,
                              &gen));
    h = std::min(h, time_loop([&](auto& r) {{ hand.step(r); }}, n, r2, rows, feed, &hand));
  }}
  std::printf("RESULT %s generated %.3f hand %.3f loop %.3f [%lld]\\n", "{ns}", g, h, loop,
              (long long)(r1.ticks + r2.ticks + r3.ticks) % 10);
  return 0;
}}
"""


# ---- SPEC section 8: what time in state and parameters cost ---------------------------------

SECTION8_PROFILE = """
name = "bench8"
period = 0.025
[robot]
ballknown = { type = "bool" }
ball.distance = { type = "float" }
ticks = { type = "int" }
[actions]
SearchObject = "count"
[actions.GoToPose]
description = "count"
params = { speed = { type = "float", default = 1.0 } }
[actions.Kick]
description = "count"
params = { power = { type = "int", default = 3 } }
"""


def striker8() -> Machine:
    """The striker with a timeout in search, a minimum search time, a walking speed and a kick
    strength: time in state and parameters in every state."""
    return Machine(name="Striker8", states=[
        State("SearchBallState", actions=[Action("SearchObject")], transitions=[
            Transition("BallKnownT", "GoToBallState", "robot.ballknown && state.time >= 0.1")]),
        State("GoToBallState", actions=[Action("GoToPose", params=[
            Param("speed", "robot.ball.distance * 0.5")])], transitions=[
            Transition("CloseEnoughT", "KickState", "robot.ball.distance < 0.3"),
            Transition("TooLongT", "SearchBallState", "state.time > 0.5")]),
        State("KickState", actions=[Action("Kick", params=[Param("power", "state.steps + 1")])],
              transitions=[Transition("BallUnknownT", "SearchBallState", "!robot.ballknown")]),
    ])


HAND8 = """
namespace s8 {
// What a programmer would type for the same behaviour: the state, the step number and the
// step the state was entered in (stored on the transition), the time as k * period.
struct Hand {
  int state = 0;
  std::int64_t k = -1;
  std::int64_t entered = 0;
  static constexpr double period = 0.025;
  int step(Robot& robot) {
    ++k;
    const double now = static_cast<double>(k) * period;
    const double time = now - static_cast<double>(entered) * period;
    switch (state) {
      case 0:
        actions::SearchObject(robot);
        if (robot.ballknown && time >= 0.1) { state = 1; entered = k + 1; return 0; }
        return -1;
      case 1:
        actions::GoToPose(robot, robot.ball.distance * 0.5);
        if (robot.ball.distance < 0.3) { state = 2; entered = k + 1; return 0; }
        if (time > 0.5) { state = 0; entered = k + 1; return 1; }
        return -1;
      case 2:
        actions::Kick(robot, k - entered + 1);
        if (!robot.ballknown) { state = 0; entered = k + 1; return 0; }
        return -1;
    }
    return -1;
  }
};
}  // namespace s8
"""


def section8_source(steps: int, repeats: int) -> str:
    """The striker8 case: generated against hand-written, both against the engine's trace."""
    spec = striker()
    rows = inputs(spec, ROWS)
    machine = striker8()
    robot = Robot()
    engine = Engine(machine, profile=parse_profile(SECTION8_PROFILE),
                    actions={a: lambda robot, **args: None
                             for a in ("SearchObject", "GoToPose", "Kick")}, robot=robot)
    index = {s.id: i for i, s in enumerate(machine.states)}
    expected = []
    for known, distance in rows:
        robot.ballknown, robot.ball.distance = known, distance
        engine.step()
        expected.append(index[engine.active_state])
    table = ",\n".join("{" + ", ".join(_literal(v) for v in row) + "}" for row in rows)
    return f"""
#include "s8/controller.hpp"
namespace s8::actions {{
void SearchObject(Robot& robot) {{ robot.ticks += 1; }}
void GoToPose(Robot& robot, double speed) {{ robot.ticks += static_cast<std::int64_t>(speed * 8); }}
void Kick(Robot& robot, std::int64_t power) {{ robot.ticks += power; }}
}}
namespace s8::bench {{
struct Row {{ bool f0; double f1; }};
const Row rows[{ROWS}] = {{
{table}}};
const int expected[{ROWS}] = {{{', '.join(map(str, expected))}}};
}}
{HAND8}
int run_s8() {{
  using namespace s8::bench;
  auto feed = [](auto& r, const Row& v) {{ r.ballknown = v.f0; r.ball.distance = v.f1; }};
  s8::Robot r0{{}}, r2{{}}, r3{{}};
  s8::Striker8 gen(r0);
  s8::Robot& r1 = gen.robot();
  s8::Hand hand;
  for (long i = 0; i < {ROWS}; ++i) {{
    feed(r1, rows[i]);
    feed(r2, rows[i]);
    gen.step();
    hand.step(r2);
    if (gen.leaf() != expected[i] || hand.state != expected[i] || r1.ticks != r2.ticks) {{
      std::printf("TRACE DIFFERS s8 at step %ld: engine %d generated %d hand %d\\n", i,
                  expected[i], gen.leaf(), hand.state);
      return 1;
    }}
  }}
  const long n = {steps};
  double loop = 1e30, g = 1e30, h = 1e30;
  for (int rep = 0; rep < {repeats}; ++rep) {{
    loop = std::min(loop, time_loop([](auto& r) {{ (void)r; }}, n, r3, rows, feed, nullptr));
    g = std::min(g, time_loop([&](auto& r) {{ (void)r; gen.step(); }}, n, r1, rows, feed,
                              &gen));
    h = std::min(h, time_loop([&](auto& r) {{ hand.step(r); }}, n, r2, rows, feed, &hand));
  }}
  std::printf("RESULT %s generated %.3f hand %.3f loop %.3f [%lld]\\n", "s8", g, h, loop,
              (long long)(r1.ticks + r2.ticks + r3.ticks) % 10);
  return 0;
}}
"""


CASES = (("striker", striker), ("s100", lambda: synthetic(100)),
         ("s1000", lambda: synthetic(1000)))


def build(work: Path, steps: int, repeats: int, target: str = "cpp",
          section8: bool = True) -> Path:
    """Generate every case, compile the one program; returns the binary. ``section8``: also
    the striker with time and parameters (a target that predates them cannot run it)."""
    specs = [make() for _, make in CASES]
    profile = profile_for(specs)
    parts = ["#include <cstdint>\n", DRIVER]
    for (ns, _), spec in zip(CASES, specs, strict=True):
        result = generate(to_machine(spec), target, work / ns, profile=profile, namespace=ns)
        parts.append(case_source(spec, ns, result.view["machine"]["cls"], steps, repeats))
    if section8:
        generate(striker8(), target, work / "s8", profile=parse_profile(SECTION8_PROFILE),
                 namespace="s8")
        parts.append(section8_source(steps, repeats))
    parts.append("int main() {\n" + "".join(f"  if (run_{ns}()) return 1;\n"
                                               for ns, _ in CASES)
                 + ("  if (run_s8()) return 1;\n" if section8 else "") + "  return 0;\n}\n")
    (work / "bench.cpp").write_text("".join(parts), encoding="utf-8")
    subprocess.run(["g++", "-std=c++17", "-O2", "-Wall", "-Wextra", "-Werror", "-o", "bench",
                    "bench.cpp"], cwd=work, check=True)
    return work / "bench"


def run(binary: Path) -> dict[str, tuple[float, float, float]]:
    """case -> (generated, hand, loop) ns/step."""
    done = subprocess.run([str(binary)], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(done.stdout + done.stderr)
    out = {}
    for line in done.stdout.splitlines():
        _, ns, _, g, _, h, _, loop, _ = line.split()
        out[ns] = (float(g), float(h), float(loop))
    return out


def big(n: int, seed: int = 1) -> Machine:
    rng = random.Random(seed)
    states = []
    for i in range(n):
        transitions = [Transition(f"T{i}_{k}", f"S{rng.randrange(n)}",
                                  rng.choice([f"robot.k == {rng.randrange(16)}",
                                              f"robot.ballknown && robot.a < 0.{k + 1}"]))
                       for k in range(rng.randint(2, 3))]
        states.append(State(f"S{i}", actions=[Action(f"Act{i % 3}")], transitions=transitions))
    return Machine(name=f"Big{n}", states=states)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    parser.add_argument("--cpp-target", default="cpp", help="C++ target folder to time")
    parser.add_argument("--keep", metavar="DIR", help="work in DIR and keep the sources")
    args = parser.parse_args()
    steps, repeats = (500_000, 5) if args.quick else (2_000_000, 15)
    with tempfile.TemporaryDirectory(prefix="fsc-bench-") as tmp:
        work = Path(args.keep or tmp)
        t0 = time.perf_counter()
        binary = build(work, steps, repeats, args.cpp_target, args.cpp_target == "cpp")
        print(f"compiled both controllers of the three machines into one program in "
              f"{time.perf_counter() - t0:.1f} s (g++ -std=c++17 -O2); traces verified")
        results = run(binary)
        for ns, (g, h, loop) in results.items():
            print(f"{ns:8} generated {g:6.2f} ns/step | hand switch {h:6.2f} ns/step | "
                  f"generated/hand {g / h:.3f}x (input loop alone {loop:.2f} ns)")
        huge = big(10_000, seed=3)
        profile = profile_for([make() for _, make in CASES])
        for target in ("cpp", "python"):
            t0 = time.perf_counter()
            result = generate(huge, target, work / f"huge-{target}", profile=profile)
            seconds = time.perf_counter() - t0
            size = sum(p.stat().st_size for p in result.files)
            print(f"generated {target:6} for 10,000 states in {seconds:.2f} s, "
                  f"{size / 1e6:.1f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
