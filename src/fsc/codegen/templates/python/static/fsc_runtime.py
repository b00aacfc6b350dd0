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


class _Unbound:
    """The actions of a controller given no actions module: each is recorded, none runs."""

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return _nothing


def _nothing(robot):
    pass


class Controller:
    """Base of generated controllers: ``leaves`` (the chain of each leaf), ``initial_leaf``
    and ``build_step`` (the step, generated).

    ``step()`` is the hot call: it returns the id of the transition taken (None: none) and
    builds nothing. ``record()`` is the trace line (SPEC section 7) of the last step, built on
    demand; ``step_record(explain=False)`` steps and returns it. Each controller is an
    instance of its own subclass whose ``step`` method is its generated step (a method call
    is Python's cheapest call).
    """

    name = ""
    leaves = ()
    initial_leaf = 0
    fields = None
    initial: dict = {}  # field name -> value before any input; each controller sets its own
    functions = ()
    sites: dict = {}

    def __new__(cls, *args, **kwargs):
        own = type(cls.__name__, (cls,), {"__module__": cls.__module__,
                                          "__qualname__": cls.__qualname__})
        return super().__new__(own)

    def __init__(self, actions=None, robot=None):
        # the conditions call platform functions as globals of the generated module
        generated = sys.modules[type(self).__module__]
        for name, function in self.functions:
            implementation = getattr(actions, function, None)
            if implementation is None:
                raise ControllerError(f"platform function {function} has no implementation "
                                      f"in {getattr(actions, '__file__', actions)}")
            setattr(generated, name, implementation)
        self._actions = actions if actions is not None else _Unbound()
        self._plan = [self._plan_leaf(chain, actions) for chain in self.leaves]
        self._rows = [(plan[0], plan[1], [c[0] for c in plan[2]]) for plan in self._plan]
        self._placed_at = 0
        self._checked = None
        self._get = None
        self.robot = robot if robot is not None else Robot(self.fields, self.initial)

    @property
    def robot(self):
        return self._robot

    @robot.setter
    def robot(self, robot):
        """Attach a robot: the step is built over it, going on where it was."""
        position = self._get() if self._get is not None else (0, self.initial_leaf, None, -1)
        self._robot = robot
        step, self._get, self._put = self.build_step(robot, self._actions, self._fail)
        type(self).step = step
        self._put(*position)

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

    def step(self):  # replaced per instance by the generated step
        """One planner step (SPEC section 2); returns the id of the transition taken."""
        raise AssertionError("unreachable: __init__ installs the generated step")

    def reset(self):
        """Back to before the first step."""
        self._put(0, self.initial_leaf, None, -1)
        self._placed_at = 0
        self._checked = None

    @property
    def leaf(self):
        return self._get()[1]

    @property
    def step_count(self):
        return self._get()[0]

    @property
    def active_state(self):
        return self._plan[self.leaf][0]

    def record(self):
        """The trace line of the last step (a dict; None before the first step)."""
        steps, leaf, last, taken_at = self._get()
        if steps == self._placed_at:
            return None
        if taken_at == steps:  # the last step took a transition: it ran in that leaf
            leaf, transition = last
        else:
            transition = None
        state, active, actions = self._rows[leaf]
        line = {"step": steps - 1, "state": state, "active": list(active),
                "actions": list(actions), "transition": transition}
        if self._checked is not None and self._checked[0] == steps:
            line["checked"] = self._checked[1]
        return line

    def step_record(self, explain=False):
        """One step (explain: every condition checked is recorded); its trace line."""
        if explain:
            self._step_explain()
        else:
            self.step()
        return self.record()

    def _step_explain(self):
        """The step of explain mode: the machine's classes walked, every condition noted."""
        steps, leaf, last, taken_at = self._get()
        state, _active, calls, candidates = self._plan[leaf]
        robot = self._robot
        for action_id, implementation, owner in calls:
            if implementation is not None:
                try:
                    implementation(robot)
                except Exception as exc:
                    raise ControllerError(f"step {steps}: state {owner}: action {action_id} "
                                          f"failed: {exc}") from exc
        checked = []
        for transition_id, condition, target in candidates:
            try:
                value = condition(robot)
            except Exception as exc:
                raise ControllerError(f"step {steps}: state {state}: transition "
                                      f"{transition_id}: {exc}") from exc
            checked.append([transition_id, value])
            if value:
                last, taken_at = (leaf, transition_id), steps + 1
                if target is not None:
                    leaf = target
                break
        self._put(steps + 1, leaf, last, taken_at)
        self._checked = (steps + 1, checked)

    def _fail(self, exc, leaf, steps):
        """The step raised ``exc``: say which action or condition from the failing line."""
        site = None
        tb = exc.__traceback__
        code = type(self).build_step.__code__.co_filename
        while tb is not None:
            if tb.tb_frame.f_code.co_filename == code:
                site = self.sites.get(tb.tb_lineno, site)
            tb = tb.tb_next
        if site is None:
            raise exc
        kind, element, owner = site
        state = self._plan[leaf][0]
        if kind == "action":
            raise ControllerError(f"step {steps - 1}: state {owner}: action {element} failed: "
                                  f"{exc}") from exc
        raise ControllerError(f"step {steps - 1}: state {state}: transition {element}: "
                              f"{exc}") from exc

    def run(self, inputs, steps=None, explain=False):
        """Trace lines for ``inputs`` (flattened dicts, one per step; a field keeps its value
        when a later line omits it); ``steps`` beyond the inputs repeat the last values."""
        lines = []
        count = len(inputs) if steps is None else steps
        for k in range(count):
            if k < len(inputs):
                for name, value in inputs[k].items():
                    self.robot.set(name, value)
            lines.append(self.step_record(explain))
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
            line = controller.step_record(args.explain)
            print(json.dumps(line, separators=(", ", ": ")))
    except (OSError, ControllerError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0
