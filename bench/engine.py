"""How fast is one planner step? The engine against hand-written code and three libraries.

Run: ``.venv/bin/python bench/engine.py [--quick]``

Machines: the paper's 3-state striker (Figure 3) and synthetic machines of 100 and 1,000
states (one action and five transitions each, mostly false). Every contestant runs the same
deterministic inputs in the same polled way (set the robot's fields, then step) and must give
the same state trace as the engine (checked before anything is timed):

* ``engine``: ``fsc.engine.Engine.step()`` (conditions compiled from the design);
* ``generated Python``: ``step()`` of the controller that ``fsc generate --target python``
  writes for the design, imported here;
* ``hand if/elif step()``: a ``step()`` function holding one if/elif chain over an int state,
  what the issue calls the fair floor for any step API;
* ``hand table step()``: a ``step()`` function calling the active state's function from a
  tuple indexed by the state. With hundreds of states an if/elif chain is O(n), and a good
  programmer writes this instead; the floor used for the ratios is the faster of the two;
* ``inline chain``: the if/elif chain pasted into the loop itself (no call at all);
* ``transitions``, ``python-statemachine``, ``sismic``: one event (``step``) or eventless
  transitions, guards in priority order; the harness runs the active state's action first.

The hand-written code for 100 and 1,000 states is produced by this script with plain string
formatting from the same transition list, exactly as a programmer would type it; conditions are
written directly in Python there (no translator). ns/step is the best of several repeats of a
timed loop, so other load on the machine inflates it least; the loop's own cost (feeding the
inputs) is printed and is included in every figure.
"""

from __future__ import annotations

import argparse
import gc
import random
import sys
import tempfile
import time
import types
from dataclasses import dataclass
from pathlib import Path

from fsc.engine import Engine
from fsc.model import Action, Constant, Machine, State, Transition

# ---- the machines ------------------------------------------------------------------------


@dataclass
class Spec:
    """A machine described once, rendered to a design and to hand-written Python."""

    name: str
    states: list[str]
    actions: list[str]
    transitions: list[list[tuple[str, str, str, int]]]
    """Per state: (transition id, condition in the design language, in Python, target index)."""
    fields: list[str]
    constants: dict[str, float]


def striker() -> Spec:
    return Spec(
        name="striker (3 states)",
        states=["SearchBallState", "GoToBallState", "KickState"],
        actions=["SearchObject", "GoToPose", "Kick"],
        transitions=[
            [("BallKnownT", "robot.ballknown", "robot.ballknown", 1)],
            [("CloseEnoughT", "robot.ball.distance < threshold",
              "robot.ball.distance < 0.3", 2)],
            [("BallUnknownT", "!robot.ballknown", "not robot.ballknown", 0)],
        ],
        fields=["ballknown", "ball.distance"],
        constants={"threshold": 0.3},
    )


def synthetic(n: int) -> Spec:
    transitions = []
    for i in range(n):
        a = 0.97 + 0.002 * (i % 5)
        k = i % 10
        rows = [
            (f"T{i}_0", f"robot.a > {a}", f"robot.a > {a}", (i + 1) % n),
            (f"T{i}_1", "robot.b > 0.98 && robot.c < 0.3", "robot.b > 0.98 and robot.c < 0.3",
             (i + 7) % n),
            (f"T{i}_2", "robot.c > 0.99", "robot.c > 0.99", (i * 3 + 1) % n),
            (f"T{i}_3", "robot.a < 0.01 || robot.b < 0.005",
             "robot.a < 0.01 or robot.b < 0.005", (i + n - 1) % n),
            (f"T{i}_4", f"robot.k == {k}", f"robot.k == {k}", (i + 13) % n),
        ]
        transitions.append(rows)
    return Spec(f"synthetic ({n} states)", [f"S{i}" for i in range(n)],
                [f"Act{i}" for i in range(n)], transitions, ["a", "b", "c", "k"], {})


def to_machine(spec: Spec) -> Machine:
    states = [
        State(sid, actions=[Action(spec.actions[i])],
              transitions=[Transition(tid, spec.states[target], cond)
                           for tid, cond, _, target in spec.transitions[i]])
        for i, sid in enumerate(spec.states)
    ]
    return Machine(spec.name.split()[0], states=states,
                   constants=[Constant(k, repr(v)) for k, v in spec.constants.items()])


# ---- robot and inputs ----------------------------------------------------------------------


class Ball:
    distance = 1.0


class Robot:
    def __init__(self) -> None:
        self.ballknown = False
        self.ball = Ball()
        self.a = self.b = self.c = 0.5
        self.k = 0


def inputs(spec: Spec, steps: int, seed: int = 4) -> list[tuple]:
    """Per step, the values of spec.fields; the striker's ball is seen for stretches."""
    rng = random.Random(seed)
    rows = []
    known = False
    for _ in range(steps):
        if spec.fields[0] == "ballknown":
            if rng.random() < 0.1:
                known = not known
            rows.append((known, rng.random()))
        else:
            rows.append((rng.random(), rng.random(), rng.random(), rng.randrange(100)))
    return rows


def feeder_source(spec: Spec) -> str:
    """``robot.x = row[0]; ...`` for the spec's fields (the same in every contestant)."""
    return "; ".join(f"robot.{f} = row[{i}]" for i, f in enumerate(spec.fields))


def noop(robot) -> None:
    """Every action: a call that does nothing, so the step's own cost shows."""


# ---- the hand-written contestants -----------------------------------------------------------


def _chain_lines(spec: Spec, indent: str, assign: str) -> list[str]:
    lines = []
    for i, rows in enumerate(spec.transitions):
        keyword = "if" if i == 0 else "elif"
        lines.append(f"{indent}{keyword} state == {i}:")
        lines.append(f"{indent}    noop(robot)")
        for j, (_, _, py, target) in enumerate(rows):
            lines.append(f"{indent}    {'if' if j == 0 else 'elif'} {py}:")
            lines.append(f"{indent}        {assign}{target}")
    return lines


def hand_chain_step(spec: Spec, robot: Robot) -> dict:
    src = ["state = 0", "def step():", "    global state"]
    src += _chain_lines(spec, "    ", "state = ")
    return _exec(src, robot)


def hand_table_step(spec: Spec, robot: Robot) -> dict:
    src = ["state = 0"]
    for i, rows in enumerate(spec.transitions):
        src += [f"def s{i}():", "    global state", "    noop(robot)"]
        for j, (_, _, py, target) in enumerate(rows):
            src += [f"    {'if' if j == 0 else 'elif'} {py}:", f"        state = {target}"]
    src.append("table = (" + ", ".join(f"s{i}" for i in range(len(spec.states))) + ",)")
    src += ["def step():", "    table[state]()"]
    return _exec(src, robot)


def inline_chain_loop(spec: Spec, robot: Robot) -> dict:
    """A loop with the chain pasted in; state kept in a local, as inline code would."""
    src = ["def loop(rows, trace=None):", "    state = 0", "    for row in rows:",
           f"        {feeder_source(spec)}"]
    src += _chain_lines(spec, "        ", "state = ")
    src += ["        if trace is not None:", "            trace.append(state)", "    return state"]
    return _exec(src, robot)


def _exec(lines: list[str], robot: Robot) -> dict:
    namespace = {"robot": robot, "noop": noop}
    exec(compile("\n".join(lines) + "\n", "<hand-written>", "exec"), namespace)
    return namespace


# ---- generated Python (fsc generate --target python), imported in this process -------------

_WORK = tempfile.TemporaryDirectory(prefix="fsc-bench-python-")


def generated_python(machine: Machine, robot: Robot, target: str | None = None):
    """A controller of the generated Python module for ``machine`` over ``robot``, every action
    the same no-op (``target``: another Python target folder, e.g. an older one)."""
    from fsc.codegen import generate
    from fsc.codegen.backends import load_python_controller

    outdir = Path(_WORK.name) / f"{machine.name}-{len(list(machine.all_states()))}"
    result = generate(machine, target or GENERATED_PYTHON_TARGET or "python", outdir)
    controller_class, _ = load_python_controller(result)
    actions = types.SimpleNamespace(**{a: noop for s in machine.states for a in
                                       (x.id for x in s.actions)})
    return controller_class(actions, robot=robot)


GENERATED_PYTHON_TARGET: str | None = None
"""``--python-target DIR`` (bench/steps.py): time another Python target instead."""


# ---- the libraries (driven in the same polled way) ------------------------------------------


def _guard(py: str, robot: Robot):
    return eval(f"lambda: {py}", {"robot": robot})  # bench-authored text, not a design


def lib_transitions(spec: Spec, robot: Robot):
    import transitions

    class Model:
        pass

    model = Model()
    machine = transitions.Machine(model=model, states=spec.states, initial=spec.states[0],
                                  auto_transitions=False)
    for i, rows in enumerate(spec.transitions):
        for _, _, py, target in rows:
            machine.add_transition("step", spec.states[i], spec.states[target],
                                   conditions=[_guard(py, robot)])
    acts = {s: noop for s in spec.states}

    def step():
        acts[model.state](robot)
        model.step()

    return step, lambda: model.state


def lib_statemachine(spec: Spec, robot: Robot):
    from statemachine.io import create_machine_class_from_definition

    states = {}
    for i, rows in enumerate(spec.transitions):
        states[spec.states[i]] = {
            "initial": i == 0,
            "on": {"step": [{"target": spec.states[t], "cond": _guard(py, robot)}
                            for _, _, py, t in rows]},
        }
    sm = create_machine_class_from_definition("Bench", states=states)()
    acts = {s: noop for s in spec.states}

    def current() -> str:
        (value,) = sm.configuration_values
        return value

    def step():
        acts[current()](robot)
        sm.send("step")

    return step, current


def lib_sismic(spec: Spec, robot: Robot):
    from sismic.interpreter import Interpreter
    from sismic.model import BasicState, CompoundState, Statechart
    from sismic.model import Transition as SismicTransition

    chart = Statechart("bench")
    chart.add_state(CompoundState("root", initial=spec.states[0]), None)
    for s in spec.states:
        chart.add_state(BasicState(s), "root")
    for i, rows in enumerate(spec.transitions):
        for j, (_, _, py, target) in enumerate(rows):
            # Eventless transitions; a higher priority wins, so the first row gets the highest.
            chart.add_transition(SismicTransition(spec.states[i], spec.states[target],
                                                  guard=py, priority=len(rows) - j))
    interpreter = Interpreter(chart, initial_context={"robot": robot})
    interpreter.execute_once()  # enters the initial configuration
    acts = {s: noop for s in spec.states}

    def current() -> str:
        return interpreter.configuration[-1]

    def step():
        acts[current()](robot)
        interpreter.execute_once()

    return step, current


# ---- timing ---------------------------------------------------------------------------------


def timed_loop(spec: Spec, robot: Robot, call: str, names: dict) -> callable:
    """``loop(rows)``: feed each row, then run ``call`` (the contestant's step)."""
    src = ["def loop(rows):", "    for row in rows:", f"        {feeder_source(spec)}"]
    if call:
        src.append(f"        {call}")
    namespace = {"robot": robot, **names}
    exec(compile("\n".join(src) + "\n", "<loop>", "exec"), namespace)
    return namespace["loop"]


def best_ns(loop, rows, repeats: int, reset=None) -> float:
    return interleaved_best([(loop, reset)], rows, repeats)[0]


def interleaved_best(contestants: list[tuple], rows, repeats: int) -> list[float]:
    """Best ns/step of each ``(loop, reset)``, repeats taken in turns, so that a burst of
    load on the machine hits every contestant alike instead of one of them."""
    best = [float("inf")] * len(contestants)
    gc.disable()
    try:
        for _ in range(repeats):
            for i, (loop, reset) in enumerate(contestants):
                if reset:
                    reset()
                t0 = time.perf_counter_ns()
                loop(rows)
                best[i] = min(best[i], (time.perf_counter_ns() - t0) / len(rows))
    finally:
        gc.enable()
    return best


def state_trace(step, current, rows, spec: Spec, robot: Robot) -> list[str]:
    feed = timed_loop(spec, robot, "", {})
    trace = []
    for row in rows:
        feed([row])
        step()
        trace.append(current())
    return trace


def bench(spec: Spec, check_steps: int, timed_steps: int, lib_steps: int, repeats: int
          ) -> tuple[list[tuple], float, int]:
    robot = Robot()
    rows = inputs(spec, check_steps)
    timed_rows = rows[:timed_steps]
    lib_rows = rows[:lib_steps]
    machine = to_machine(spec)
    actions = {a: noop for a in spec.actions}
    t0 = time.perf_counter()
    engine = Engine(machine, actions=actions, robot=robot)
    compile_ms = (time.perf_counter() - t0) * 1000

    # The reference: the engine's state trace (active state after each step).
    reference = state_trace(engine.step, lambda: engine.active_state, rows, spec, robot)
    engine.reset()
    names = spec.states

    def check(label: str, trace: list) -> None:
        n = len(trace)
        if trace != reference[:n]:
            bad = next(i for i in range(n) if trace[i] != reference[i])
            sys.exit(f"{spec.name}: {label} differs from the engine at step {bad}: "
                     f"{trace[bad]} != {reference[bad]}")

    # (label, kind, loop, reset) of every fast contestant, timed in turns below.
    fast: list[tuple] = [("loop alone (feeding inputs)", None, timed_loop(spec, robot, "", {}),
                          None)]
    fast.append(("engine step()", "engine",
                 timed_loop(spec, robot, "engine.step()", {"engine": engine}), engine.reset))
    # For information: what explain mode and a listener cost when they are on.
    explaining = Engine(machine, actions=actions, robot=robot, explain=True)
    listened = Engine(machine, actions=actions, robot=robot)
    listened.add_listener(on_step=lambda record: None)
    for label, other in (("  engine, explain on", explaining),
                         ("  engine, one listener", listened)):
        fast.append((label, None, timed_loop(spec, robot, "engine.step()", {"engine": other}),
                     other.reset))

    for label, build in (("hand if/elif step()", hand_chain_step),
                         ("hand table step()", hand_table_step)):
        ns = build(spec, robot)
        check(label, state_trace(ns["step"], lambda ns=ns: names[ns["state"]], rows, spec,
                                 robot))

        def reset(ns=ns) -> None:
            ns["state"] = 0

        fast.append((label, "hand", timed_loop(spec, robot, "step()", {"step": ns["step"]}),
                     reset))

    controller = generated_python(machine, robot)
    check("generated Python", state_trace(controller.step, lambda: controller.active_state,
                                          rows, spec, robot))
    fast.append(("generated Python step()", "generated",
                 timed_loop(spec, robot, "controller.step()", {"controller": controller}),
                 controller.reset))

    inline = inline_chain_loop(spec, robot)["loop"]
    trace: list[int] = []
    inline(rows, trace)
    check("inline chain", [names[s] for s in trace])
    fast.append(("inline chain", None, inline, None))
    timings = interleaved_best([(loop, reset) for _, _, loop, reset in fast], timed_rows,
                               repeats)
    results = [(label, ns, kind) for (label, kind, _, _), ns in zip(fast, timings, strict=True)]

    for label, build in (("transitions", lib_transitions),
                         ("python-statemachine", lib_statemachine), ("sismic", lib_sismic)):
        step, current = build(spec, robot)
        check(label, state_trace(step, current, lib_rows, spec, robot))
        step, current = build(spec, robot)  # fresh, from the initial state
        loop = timed_loop(spec, robot, "step()", {"step": step})
        results.append((label, best_ns(loop, lib_rows, max(1, repeats // 4)), "lib"))
    return results, compile_ms, len(set(reference[:timed_steps]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    args = parser.parse_args()
    check_steps, timed_steps, lib_steps, repeats = (
        (2_000, 1_000, 200, 3) if args.quick else (50_000, 5_000, 1_000, 25))
    print(__doc__.split("\n\n")[0])
    print(f"traces checked over {check_steps} steps (libraries {lib_steps}); timed: the first "
          f"{timed_steps} steps (libraries {lib_steps}), best of {repeats} repeats (short "
          f"loops, so a preempted one is simply not the best); Python "
          f"{sys.version.split()[0]}\n")
    worst = worst_generated = 0.0
    for spec in (striker(), synthetic(100), synthetic(1000)):
        results, compile_ms, visited = bench(spec, check_steps, timed_steps, lib_steps,
                                             repeats)
        by = {label: ns for label, ns, _ in results}
        empty = by["loop alone (feeding inputs)"]
        floor = min(by["hand if/elif step()"], by["hand table step()"])
        fastest_lib = min(ns for _, ns, kind in results if kind == "lib")
        print(f"{spec.name}: engine compiled in {compile_ms:.0f} ms; "
              f"{visited} states visited while timed; all traces equal")
        print(f"  {'contestant':30} {'ns/step':>10} {'/ hand step()':>14} "
              f"{'net of loop':>12}")
        for label, ns, _ in results:
            ratio = ns / floor
            net = f"{(ns - empty) / (floor - empty):11.2f}x" if label != results[0][0] else ""
            print(f"  {label:30} {ns:10.0f} {ratio:13.2f}x {net:>12}")
        worst = max(worst, by["engine step()"] / floor)
        worst_generated = max(worst_generated, by["generated Python step()"] / floor)
        print(f"  engine vs fastest library: {fastest_lib / by['engine step()']:.0f}x faster\n")
    print("'/ hand step()': ns/step over the faster of the two hand-written step() functions "
          "(the if/elif chain is\nO(states): a good programmer switches to the table); "
          "'net of loop': the same ratio after\nsubtracting the loop's own cost, i.e. step "
          "against step.")
    print(f"worst engine / hand-written step(): {worst:.2f}x (target <= 1.15x); generated "
          f"Python: {worst_generated:.2f}x (target <= 1.2x)")


if __name__ == "__main__":
    main()
