"""fsc_runtime: the runtime of FSC Designer's Python target (part of fsc, not generated).

Generated modules define one class per state and per transition extending :class:`State` and
:class:`Transition`, and a controller extending :class:`Controller`. Nothing here imports fsc:
generated code runs with Python alone. The step follows SPEC section 2: the actions of the active
chain outermost first, then the transitions of the leaf, its parent and so on outward; the first
true condition is taken. Trace lines are SPEC section 7's.
"""

import argparse
import json
import sys


class ControllerError(Exception):
    """A condition or action failed; the message names the step, state and element."""


class UnsetFieldError(AttributeError):
    def __init__(self, field):
        super().__init__(f"robot field {field!r} has no value yet")
        self.field = field


class Fields:
    """One level of the robot: attributes are fields or nested levels."""

    def __init__(self, path=""):
        object.__setattr__(self, "_path", path)

    def __getattr__(self, name):
        # called only for a missing attribute: normal reads cost nothing extra
        if name.startswith("__"):
            raise AttributeError(name)
        raise UnsetFieldError(self._path + name)


_TYPES = {"bool": (bool,), "int": (int,), "float": (int, float)}
_DEFAULTS = {"bool": False, "int": 0, "float": 0.0}


class Robot(Fields):
    """The abstract robot: typed fields start at false/0/0.0; without types (no platform) any
    dotted name is accepted and reading one never set is an error."""

    def __init__(self, fields=None, initial=None):
        super().__init__("")
        object.__setattr__(self, "_types", dict(fields) if fields is not None else None)
        initial = initial or {}
        for name, kind in (fields or {}).items():
            self.set(name, initial.get(name, _DEFAULTS[kind]))

    def set(self, name, value):
        types = self._types
        if types is not None:
            if name not in types:
                raise ValueError(f"the platform declares no robot field {name!r}")
            kind = types[name]
            if not isinstance(value, _TYPES[kind]) or (isinstance(value, bool) and kind != "bool"):
                raise ValueError(f"field {name!r} is {kind}, not {value!r}")
            if kind == "float":
                value = float(value)
        *parents, leaf = name.split(".")
        level = self
        path = ""
        for part in parents:
            path += part + "."
            child = level.__dict__.get(part)
            if not isinstance(child, Fields):
                if child is not None:
                    raise ValueError(f"{path[:-1]!r} is a field, it cannot hold {name!r}")
                child = Fields(path)
                object.__setattr__(level, part, child)
            level = child
        object.__setattr__(level, leaf, value)


def flatten(data, prefix=""):
    """``{"ball": {"distance": 1}}`` -> ``{"ball.distance": 1}``; refuses non-numbers."""
    flat = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if not all(p.isidentifier() and not p.startswith("_") for p in name.split(".")):
            raise ValueError(f"{name!r} is not a robot field name")
        if isinstance(value, dict):
            flat.update(flatten(value, name + "."))
        elif isinstance(value, bool | int | float):
            flat[name] = value
        else:
            raise ValueError(f"field {name!r}: {value!r} is not a number or true/false")
    return flat


class Transition:
    """Base of generated transitions: ``condition(robot)``, ``target_leaf`` (None: none)."""

    id = ""
    index = -1
    target_leaf = None

    @staticmethod
    def condition(robot):
        return True


class State:
    """Base of generated states: ``actions`` ((id, function name), ...), ``transitions``."""

    id = ""
    actions = ()
    transitions = ()


class Controller:
    """Base of generated controllers: ``leaves`` (the chain of each leaf), ``initial_leaf``."""

    name = ""
    leaves = ()
    initial_leaf = 0
    fields = None
    initial: dict = {}  # field name -> value before any input; each controller sets its own
    functions = ()

    def __init__(self, actions=None, robot=None):
        self.robot = robot if robot is not None else Robot(self.fields, self.initial)
        # the conditions call platform functions as globals of the generated module
        generated = sys.modules[type(self).__module__]
        for name, function in self.functions:
            implementation = getattr(actions, function, None)
            if implementation is None:
                raise ControllerError(f"platform function {function} has no implementation "
                                      f"in {getattr(actions, '__file__', actions)}")
            setattr(generated, name, implementation)
        self._plan = [self._plan_leaf(chain, actions) for chain in self.leaves]
        self.reset()

    @staticmethod
    def _plan_leaf(chain, module):
        calls = []
        for state in chain:
            for action_id, function in state.actions:
                implementation = getattr(module, function, None) if module else None
                if implementation is None and module is not None:
                    raise ControllerError(f"action {action_id} has no implementation in "
                                          f"{getattr(module, '__file__', module)}")
                calls.append((action_id, implementation, state.id))
        selecting = [t for state in reversed(chain) for t in state.transitions]
        return (chain[-1].id, [s.id for s in chain], calls,
                [(t.id, t.condition, t.target_leaf) for t in selecting])

    def reset(self):
        self.leaf = self.initial_leaf
        self.step_count = 0

    @property
    def active_state(self):
        return self._plan[self.leaf][0]

    def step(self, explain=False):
        """One planner step; returns its trace line (a dict)."""
        state, active, calls, candidates = self._plan[self.leaf]
        robot = self.robot
        n = self.step_count
        for action_id, implementation, owner in calls:
            if implementation is not None:
                try:
                    implementation(robot)
                except Exception as exc:
                    raise ControllerError(f"step {n}: state {owner}: action {action_id} failed: "
                                          f"{exc}") from exc
        taken = None
        checked = [] if explain else None
        for transition_id, condition, target in candidates:
            try:
                value = condition(robot)
            except Exception as exc:
                raise ControllerError(f"step {n}: state {state}: transition {transition_id}: "
                                      f"{exc}") from exc
            if explain:
                checked.append([transition_id, value])
            if value:
                taken = transition_id
                if target is not None:
                    self.leaf = target
                break
        self.step_count = n + 1
        line = {"step": n, "state": state, "active": list(active),
                "actions": [c[0] for c in calls], "transition": taken}
        if explain:
            line["checked"] = checked
        return line

    def run(self, inputs, steps=None, explain=False):
        """Trace lines for ``inputs`` (flattened dicts, one per step; a field keeps its value
        when a later line omits it); ``steps`` beyond the inputs repeat the last values."""
        lines = []
        count = len(inputs) if steps is None else steps
        for k in range(count):
            if k < len(inputs):
                for name, value in inputs[k].items():
                    self.robot.set(name, value)
            lines.append(self.step(explain))
        return lines


def read_inputs(stream, name):
    inputs = []
    for number, text in enumerate(stream, 1):
        if not text.strip():
            continue
        try:
            data = json.loads(text)
            if not isinstance(data, dict):
                raise ValueError("expected a JSON object")
            inputs.append(flatten(data))
        except ValueError as exc:
            raise ControllerError(f"{name}:{number}: {exc}") from None
    return inputs


def main(controller_class, actions, argv=None):
    parser = argparse.ArgumentParser(description=f"Run controller {controller_class.name}.")
    parser.add_argument("--inputs", default="-", help="INPUTS.jsonl (default: stdin)")
    parser.add_argument("--steps", type=int, default=None)
    parser.add_argument("--explain", action="store_true")
    args = parser.parse_args(argv)
    try:
        if args.inputs == "-":
            inputs = read_inputs(sys.stdin, "<stdin>")
        else:
            with open(args.inputs, encoding="utf-8") as stream:
                inputs = read_inputs(stream, args.inputs)
        controller = controller_class(actions)
        count = len(inputs) if args.steps is None else args.steps
        for k in range(count):
            if k < len(inputs):
                for name, value in inputs[k].items():
                    try:
                        controller.robot.set(name, value)
                    except ValueError as exc:
                        raise ControllerError(f"{args.inputs}: step {k}: {exc}") from None
            print(json.dumps(controller.step(args.explain), separators=(", ", ": ")))
    except (OSError, ControllerError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0
