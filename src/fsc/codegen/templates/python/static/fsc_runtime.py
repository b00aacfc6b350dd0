"""fsc_runtime: the runtime of FSC Designer's Python target (part of fsc, not generated).

Generated modules define one class per state and per transition extending :class:`State` and
:class:`Transition`, and a controller extending :class:`Controller`. Nothing here imports fsc:
generated code runs with Python alone. The step follows SPEC section 2: the actions of the active
chain outermost first, then the transitions of the leaf, its parent and so on outward; the first
true condition is taken. Trace lines are SPEC section 7's.
"""

import argparse
import importlib
import json
import math
import sys
import types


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


def _nothing(robot, **params):
    pass


_STEP_FUNCTIONS = ("step", "step_traced")
_LEAF_FUNCTIONS = ("leaf_", "decide_", "act_", "traced_leaf_", "traced_decide_", "traced_act_")


class Controller:
    """Base of generated controllers: ``leaves`` (the chain of each leaf), ``initial_leaf`` and
    the module's step functions (``step``, ``step_traced``, per-leaf functions and tables).

    Each controller runs the module's step functions over a namespace of its own: a copy of
    the module's globals that holds its robot, its actions and its state, so the generated
    step reads them as a hand-written step function reads its globals. ``step()`` is the hot
    call: it returns the id of the transition taken (None: none) and builds nothing;
    ``step_record(explain=False)`` makes a step and returns its trace line (SPEC section 7).
    Each controller is an instance of its own subclass whose ``step`` method is its step (a
    method call is Python's cheapest call).
    """

    name = ""
    leaves = ()
    initial_leaf = 0
    fields = None
    initial: dict = {}  # field name -> value before any input; each controller sets its own
    functions = ()
    sites: dict = {}
    order = "act-decide"
    clock = False
    period = 0.01
    depth = 1
    has_args = False

    def __new__(cls, *args, **kwargs):
        own = type(cls.__name__, (cls,), {"__module__": cls.__module__,
                                          "__qualname__": cls.__qualname__})
        return super().__new__(own)

    def __init__(self, actions=None, robot=None):
        self._module = sys.modules[type(self).__module__]
        # the conditions call platform functions as globals of the generated module
        for name, function in self.functions:
            implementation = getattr(actions, function, None)
            if implementation is None:
                raise ControllerError(f"platform function {function} has no implementation "
                                      f"in {getattr(actions, '__file__', actions)}")
            setattr(self._module, name, implementation)
        self._rows = []
        bound = {}
        for chain in self.leaves:
            calls = []
            for state in chain:
                for action_id, function in state.actions:
                    implementation = getattr(actions, function, None) if actions else None
                    if implementation is None and actions is not None:
                        raise ControllerError(f"action {action_id} has no implementation in "
                                              f"{getattr(actions, '__file__', actions)}")
                    bound["do_" + function] = implementation or _nothing
                    calls.append(action_id)
            self._rows.append((chain[-1].id, [s.id for s in chain], calls))
        self._ns = dict(vars(self._module))
        self._ns.update(bound, fail=self._fail, backwards=self._backwards)
        functions = {}
        for name, value in vars(self._module).items():
            if isinstance(value, types.FunctionType) and value.__module__ == \
                    self._module.__name__ and (name in _STEP_FUNCTIONS or
                                               name.startswith(_LEAF_FUNCTIONS)):
                functions[value] = self._ns[name] = types.FunctionType(
                    value.__code__, self._ns, name, value.__defaults__)
        for name, value in vars(self._module).items():
            if isinstance(value, tuple) and value and all(v in functions for v in value
                                                          if isinstance(v, types.FunctionType)):
                if all(isinstance(v, types.FunctionType) for v in value):
                    self._ns[name] = tuple(functions[v] for v in value)
        type(self).step = self._ns["step"]
        self._traced = self._ns["step_traced"]
        self.robot = robot if robot is not None else Robot(self.fields, self.initial)
        self.reset()

    @property
    def robot(self):
        return self._ns["robot"]

    @robot.setter
    def robot(self, robot):
        self._ns["robot"] = robot

    def step(self, now=None):  # replaced per instance by the generated step
        """One planner step (SPEC section 2); returns the id of the transition taken."""
        raise AssertionError("unreachable: __init__ installs the generated step")

    def reset(self):
        """Back to before the first step: the initial configuration, step 0."""
        ns = self._ns
        ns["leaf"] = self.initial_leaf
        ns["checked"] = ns["args"] = None
        if self.clock:
            ns["k"] = -1
            ns["clock_now"] = float("-inf")
            ns["enter_from"] = 0
            for d in range(self.depth):
                ns[f"entry_step_{d}"] = 0
                ns[f"entry_time_{d}"] = 0.0
        self.step_count = 0

    @property
    def leaf(self):
        return self._ns["leaf"]

    @property
    def active_state(self):
        return self._rows[self.leaf][0]

    def step_record(self, explain=False, now=None):
        """One step; its trace line (explain: with every condition checked, in order)."""
        ns = self._ns
        before = ns["leaf"]
        traced = explain or self.has_args
        step = self._traced if traced else type(self).step
        ns["args"] = None  # a step in a leaf without parameters leaves it so
        try:
            taken = (step(self) if now is None else step(self, now)) if self.clock \
                else step(self)
        except ControllerError as exc:
            self.step_count += 1  # the failed step was made, as far as it went
            raise ControllerError(f"step {self.step_count - 1}: {exc}") from exc.__cause__
        ran = ns["leaf"] if self.order == "decide-act" else before
        state, active, actions = self._rows[ran]
        line = {"step": self.step_count, "state": state, "active": list(active),
                "actions": list(actions)}
        if self.has_args:
            args = ns["args"] or (None,) * len(actions)
            if any(a for a in args):
                line["args"] = [dict(a) if a else {} for a in args]
        line["transition"] = taken
        if explain:
            line["checked"] = [list(c) for c in ns["checked"]]
        self.step_count += 1
        return line

    def _fail(self, exc):
        """The step raised ``exc``: say which action or condition from the failing line."""
        site = None
        tb = exc.__traceback__
        path = self._module.__file__
        while tb is not None:
            if tb.tb_frame.f_code.co_filename == path:
                site = self.sites.get(tb.tb_lineno, site)
            tb = tb.tb_next
        if site is None:
            raise exc
        kind, element, owner = site
        if kind == "action":
            raise ControllerError(f"state {owner}: action {element} failed: {exc}") from exc
        raise ControllerError(f"state {self.active_state}: transition {element}: {exc}") \
            from exc

    def _backwards(self, now, last):
        raise ControllerError(f"the time {now!r} is before the last step's {last!r} (a step's "
                              "time never goes backwards)")

    def run(self, inputs, steps=None, explain=False):
        """Trace lines for ``inputs`` (flattened dicts, one per step; a field keeps its value
        when a later line omits it; ``"@time"``: the step's time); ``steps`` beyond the inputs
        repeat the last values."""
        lines = []
        count = len(inputs) if steps is None else steps
        for k in range(count):
            now = None
            if k < len(inputs):
                for name, value in inputs[k].items():
                    if name == TIME_KEY:
                        now = value
                    else:
                        self.robot.set(name, value)
            lines.append(self.step_record(explain, now))
        return lines


TIME_KEY = "@time"
"""The key of an inputs line that gives the step's time in seconds (SPEC section 8.1)."""


def read_inputs(stream, name):
    """One flattened dict per line; ``"@time"`` kept as a float that never goes backwards."""
    return list(iter_inputs(stream, name))


def iter_inputs(stream, name):
    """:func:`read_inputs` one line at a time, as the lines come (a simulator in lockstep
    writes the next line only after it has read this step's record)."""
    last = None
    for number, text in enumerate(stream, 1):
        if not text.strip():
            continue
        try:
            data = json.loads(text)
            if not isinstance(data, dict):
                raise ValueError("expected a JSON object")
            time = data.pop(TIME_KEY, None)
            line = flatten(data)
            if time is not None:
                if isinstance(time, bool) or not isinstance(time, int | float) or \
                        not math.isfinite(time):
                    raise ValueError(f"'{TIME_KEY}' must be a number of seconds, not {time!r}")
                if last is not None and time < last:
                    raise ValueError(f"'{TIME_KEY}' goes backwards: {time!r} after {last!r}")
                line[TIME_KEY] = last = float(time)
        except ValueError as exc:
            raise ControllerError(f"{name}:{number}: {exc}") from None
        yield line


def robot_values(robot, prefix=""):
    """The robot's field values as a flat dict (dotted names): the ``"inputs"`` of a record.
    A field never given a value (no platform) is left out."""
    values = {}
    for name, value in vars(robot).items():
        if name.startswith("_"):
            continue
        if isinstance(value, Fields):
            values.update(robot_values(value, f"{prefix}{name}."))
        else:
            values[prefix + name] = value
    return values


def main(controller_class, actions, argv=None):
    parser = argparse.ArgumentParser(description=f"Run controller {controller_class.name}.")
    parser.add_argument("--inputs", default="-", help="INPUTS.jsonl (default: stdin, read "
                        "one line per step as it comes)")
    parser.add_argument("--steps", type=int, default=None)
    parser.add_argument("--explain", action="store_true")
    parser.add_argument("--record-inputs", action="store_true",
                        help='each line also says the robot\'s field values ("inputs")')
    parser.add_argument("--flush", action="store_true",
                        help="write each line at once (a simulator in lockstep reads it)")
    parser.add_argument("--link", type=int, default=None, metavar="PORT",
                        help="publish each step live to viewers on this TCP port (SPEC "
                             "section 9; 0: any free port, printed)")
    parser.add_argument("--link-host", default="127.0.0.1", metavar="HOST")
    parser.add_argument("--link-wait", type=int, default=0, metavar="N",
                        help="--link: wait for N viewers before the first step")
    args = parser.parse_args(argv)
    link = None
    try:
        if args.inputs == "-":
            inputs = iter_inputs(sys.stdin, "<stdin>")
        else:
            with open(args.inputs, encoding="utf-8") as stream:
                inputs = iter(read_inputs(stream, args.inputs))
        controller = controller_class(actions)
        if args.link is not None:
            link = _listen(controller_class, args)
        explain = args.explain or link is not None  # the link's records say 'checked'
        period = controller_class.period
        write = sys.stdout.write
        dumps = json.JSONEncoder(separators=(", ", ": ")).encode
        k = 0
        while args.steps is None or k < args.steps:
            now = None
            line = next(inputs, None)
            if line is None:
                if args.steps is None:
                    break
                inputs = iter(())  # later steps keep the last values
            else:
                for name, value in line.items():
                    if name == TIME_KEY:
                        now = value
                        continue
                    try:
                        controller.robot.set(name, value)
                    except ValueError as exc:
                        raise ControllerError(f"{args.inputs}: step {k}: {exc}") from None
            given = robot_values(controller.robot) if args.record_inputs else None
            # the line is encoded once, here: the link's copy inserts "@time" before the
            # closing brace, so the sender thread only sends bytes
            body = dumps(controller.step_record(explain, now))[:-1]
            tail = "}\n" if given is None else f", \"inputs\": {dumps(given)}}}\n"
            if link is not None and link.watched:  # published before it is written
                at = k * period if now is None else now
                link.publish(f'{body}, "{TIME_KEY}": {at!r}{tail}'.encode())
            elif link is not None:
                link.skip()
            write(body + tail)
            if args.flush:
                sys.stdout.flush()
            k += 1
    except (OSError, ControllerError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    finally:
        if link is not None:
            link.close()
    return 0


def _listen(controller_class, args):
    """``--link PORT``: the publisher, after the viewers asked for have connected."""
    # the module beside this one, imported only when a link is asked for
    fsc_link = importlib.import_module("fsc_link")
    hello = json.loads(controller_class.link_hello)
    link = fsc_link.Publisher(args.link, hello, host=args.link_host)
    print(f"{controller_class.name}: publishing on {args.link_host}:{link.port}",
          file=sys.stderr, flush=True)
    if args.link_wait:
        link.wait_for_viewers(args.link_wait)
    return link
