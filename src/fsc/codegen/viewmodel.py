"""Preparing the view model that the templates render.

All decisions are made here, in Python: class names, leaf numbering, each leaf's active chain
and the order in which transitions are selected (SPEC section 2), each transition's resulting
leaf, translated conditions with their ``.fsc`` line and column, the robot's fields as a tree.
Templates only loop over this data.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
from pathlib import Path
from typing import Any

from fsc.codegen.names import program_name, target_names
from fsc.codegen.targets import CodegenError, Target
from fsc.diagnostics import error
from fsc.model import Machine, State, is_full_id, is_identifier
from fsc.values import TYPE_DEFAULTS

LINE_RESET = "#line @FSC_LINE_RESET@"
"""Templates write ``{{ line_reset }}`` after design code under a ``#line``; the generator
replaces it with a ``#line`` back to the generated file's own next line."""

SITES_PLACEHOLDER = "@FSC_SITES@"
"""Templates write ``{{ sites_placeholder }}`` once, after every line of the step: the generator
replaces it with a Python dict, line -> (kind, id, state), of each line that ends with a
comment ``# action ID of state S`` or ``# transition ID of state S`` (a failure in the step is
traced to its element only when one happens, from the failing line)."""

STEP_CHAIN_LIMIT = 8
"""Up to this many leaves the step is one ``if`` chain over the leaf; beyond, a table of
per-leaf functions (the engine's compiled step makes the same choice, measured there)."""

STEP_CHUNK = 32
"""Leaf functions per enclosing function in a table step (one scope holding a thousand nested
functions makes CPython's compiler quadratic)."""

_RETURN = re.compile(r"\breturn\b")

_RESERVED_CLASS_NAMES = frozenset({
    "Robot", "states", "transitions", "actions", "set_field", "fsc", "std",  # C++ target
    "Controller", "State", "Transition", "math", "fsc_runtime",  # Python target
    "step", "step_traced", "leaf", "robot", "fail", "backwards", "table", "checked", "args",
    "k", "clock_now", "enter_from", "value", "controller",  # the Python step's globals
})
"""Names the generated code defines or imports beside the controller class."""

CTYPES = {"bool": ("bool", "false", "as_bool"), "int": ("std::int64_t", "0", "as_int"),
          "float": ("double", "0.0", "as_double")}


def _python_value(value, kind: str):
    if value is None:
        value = TYPE_DEFAULTS[kind]
    return float(value) if kind == "float" else value


def _cpp_literal(value, kind: str) -> str:
    if kind == "bool":
        return "true" if value else "false"
    if kind == "int":
        return str(int(value))
    text = repr(float(value))  # shortest text that reads back as the same double
    return text if any(c in text for c in ".en") else text + ".0"


_UNSAFE = re.compile(r"[^A-Za-z0-9 _.,:;()+\-'/=<>!&|%*]")


def label(text: str) -> str:
    """Free text (names, descriptions) made safe to print inside generated comments, strings
    and docstrings of any target: one line, no quotes, backslashes or control characters."""
    return _UNSAFE.sub("_", " ".join(str(text).split()))


def _c_string_body(text: str) -> str:
    """``text`` inside a C string literal (the ``#line`` file name must stay exact)."""
    if any(ord(c) < 32 or ord(c) == 127 for c in text):
        raise CodegenError(f"the design's path {text!r} holds control characters; rename it")
    text = text.replace("\\", "\\\\").replace('"', '\\"')
    # a byte of a file name that is not UTF-8 (Python holds it as a lone surrogate) is written
    # as an octal escape, which the compiler reads back as that very byte
    return "".join(f"\\{ord(c) - 0xDC00:03o}" if 0xDC80 <= ord(c) <= 0xDCFF else c
                   for c in text)


def _require_identifiers(machine: Machine) -> None:
    """Ids become class, function and file names: anything but an identifier (for a state or a
    transition an included design brought in, identifiers joined by dots) is refused."""
    for state in machine.all_states():
        for what, ident in ([("state", state.id)] + [("action", a.id) for a in state.actions]
                            + [("transition", t.id) for t in state.transitions]):
            if not (is_identifier(ident) or (what != "action" and is_full_id(ident))):
                raise CodegenError(f"{what} id {ident!r} is not an identifier "
                                   "([A-Za-z_][A-Za-z0-9_]*): it cannot become a name in code")


def header_line(design_name: str) -> str:
    return f"generated from {design_name} by fsc — do not edit"


def user_header_line(design_name: str) -> str:
    return (f"created by fsc from {design_name} once; this file is yours: fsc never "
            "overwrites it")


def build_view(machine: Machine, target: Target, *, profile=None, design_path: Path | None,
               outdir: Path, namespace: str | None = None) -> dict:
    """The template variables for ``machine`` on ``target``; raises CodegenError."""
    if not machine.states:
        raise CodegenError("the design has no states: nothing to generate")
    _require_identifiers(machine)
    lang = target.keywords
    design_name = label(design_path.name if design_path else f"{machine.name or 'design'}.fsc")
    if design_path is not None:
        line_file = Path(os.path.relpath(Path(design_path).resolve(), Path(outdir).resolve()))
        line_file_text = _c_string_body(line_file.as_posix())
    else:
        line_file_text = design_name
    machine_name = label(machine.name or (design_path.stem if design_path else "Controller"))
    cls = re.sub(r"_+", "_", re.sub(r"[^A-Za-z0-9_]", "_", machine_name)).strip("_")
    if not cls or cls[0].isdigit():
        cls = "Fsc" + cls
    cls = target_names([cls], lang, "machine")[cls]
    if cls in _RESERVED_CLASS_NAMES or cls.startswith(
            ("State_", "Transition_", "_fsc", "do_", "leaf_", "decide_", "act_", "traced_",
             "entry_")):
        cls += "Controller"  # would clash with a name the generated code itself defines

    all_states = list(machine.all_states())
    all_transitions = list(machine.all_transitions())
    state_cls = target_names([s.id for s in all_states], lang, "state")
    transition_cls = target_names([t.id for _, t in all_transitions], lang, "transition")

    from fsc.codegen import behaviour as section8

    depth_of = section8.depths(machine)
    behaviour = section8.analyse(machine, profile, _context(machine, profile))
    conditions, inferred, context = _conditions(machine, profile, target, depth_of,
                                                behaviour.param_exprs)
    section8.translate_params(behaviour, context, target.conditions)
    robot = _robot(profile, inferred)
    actions = _actions(machine, profile, lang, behaviour)

    # leaves, numbered in document order; a transition's resulting leaf is its target's
    # initial descendant (re-entering when the target is the source or an ancestor)
    parents: dict[str, State | None] = {}
    for s in all_states:
        for c in s.children:
            parents[c.id] = s
    leaf_index: dict[str, int] = {}
    for s in all_states:
        if not s.children:
            leaf_index[s.id] = len(leaf_index)

    for s in all_states:
        # State.initial_child falls back to the first child: the engine refuses such a design
        # and an SCXML processor would enter the named descendant, so refuse it here too
        if s.children and s.initial is not None and \
                s.initial not in {c.id for c in s.children}:
            raise CodegenError(f"state {s.id}: initial child {s.initial!r} is not one of its "
                               "children")

    def descend(state: State) -> State:
        while (child := state.initial_child) is not None:  # None exactly for a leaf
            state = child
        return state

    by_id = {s.id: s for s in all_states}
    state_views: dict[str, dict] = {}
    transition_views: list[dict] = []
    for index, (source, t) in enumerate(all_transitions):
        target_state = by_id.get(t.target) if t.target is not None else None
        if t.target is not None and target_state is None:
            raise CodegenError(f"transition {t.id!r} targets {t.target!r}, which does not exist")
        kind, code = conditions[t.id]
        line, column = t.source.of("cond") if t.source is not None else (None, 1)
        transition_views.append({
            "id": t.id, "cls": transition_cls[t.id], "index": index, "source": source.id,
            "target": t.target,
            "target_leaf": leaf_index[descend(target_state).id] if target_state else -1,
            "kind": kind, "code": code,
            "raw_body": kind == "raw" and bool(_RETURN.search(code)),
            "line": line if t.cond.strip() else None,
            "pad": " " * max(column - 1, 0) if line else "    ",
        })
    by_source: dict[str, list[dict]] = {}
    for view in transition_views:
        by_source.setdefault(view["source"], []).append(view)
    for s in all_states:
        parent = parents.get(s.id)
        state_views[s.id] = {
            "id": s.id, "cls": state_cls[s.id], "parent": parent.id if parent else None,
            "parent_cls": state_cls[parent.id] if parent else None,
            "leaf_index": leaf_index.get(s.id),
            "children": [c.id for c in s.children],
            "actions": [{"id": a.id, "cls": actions["names"][a.id],
                         "line": a.source.line if a.source is not None else None,
                         "args": [_arg_view(arg, actions["params"][a.id][arg["name"]])
                                  for arg in behaviour.params.get((s.id, i), [])],
                         "position": i}
                        for i, a in enumerate(s.actions)],
            "transitions": by_source.get(s.id, []),
        }

    leaves: list[dict[str, Any]] = []
    for s in all_states:
        if s.children:
            continue
        chain = []
        node: State | None = s
        while node is not None:
            chain.append(state_views[node.id])
            node = parents.get(node.id)
        chain.reverse()
        index = leaf_index[s.id]
        leaves.append({
            "index": index, "id": s.id, "cls": state_cls[s.id],
            "path": " > ".join(v["id"] for v in chain),
            "chain": chain,
            "selecting": [v for v in reversed(chain) if v["transitions"]],
            "actions": [a["id"] for v in chain for a in v["actions"]],
            "calls": [dict(a, owner=v["id"]) for v in chain for a in v["actions"]],
            "checks": _checks(chain, index),
        })
        leaves[-1]["has_args"] = any(c["args"] for c in leaves[-1]["calls"])
        offsets, first = {}, 0
        for v in chain:
            offsets[v["id"]] = first
            first += len(v["actions"])
        leaves[-1]["offsets"] = offsets
    chain_ids = {leaf["index"]: [v["id"] for v in leaf["chain"]] for leaf in leaves}
    for leaf in leaves:
        for check in leaf["checks"]:
            t = check["transition"]
            entered = section8.keep(chain_ids[leaf["index"]], chain_ids[check["next_leaf"]],
                                    t["target"])
            check["keep"] = entered

    initial = machine.initial_state
    if initial is None:
        where = "is a nested state, not a top-level one" if machine.initial in by_id \
            else "does not exist"
        raise CodegenError(f"the initial state {machine.initial!r} {where}")
    used = {call["id"] for leaf in leaves for call in leaf["calls"]}
    chunks = [leaves[i:i + STEP_CHUNK] for i in range(0, len(leaves), STEP_CHUNK)]
    # a file name (PROGRAM_controller.py, the binary): safe, short, and none of the files and
    # folders the target writes itself (the runtime's own fsc/ folder, the Makefile)
    program = program_name(machine.name or "", design_path.stem if design_path else "",
                           _own_names(target))
    return {
        "header": header_line(design_name),
        "user_header": user_header_line(design_name),
        "design_file": design_name,
        "line_file": line_file_text,
        "line_reset": LINE_RESET,
        "machine": {"name": machine_name, "cls": cls},
        "namespace": namespace or f"{program}_fsc",
        "program": program,
        "states": list(state_views.values()),
        "transitions": transition_views,
        "leaves": leaves,
        "initial_leaf": leaf_index[descend(initial).id],
        "dispatch": "chain" if len(leaves) <= STEP_CHAIN_LIMIT else "table",
        "decide_act": section8.is_decide_act(behaviour),
        "clock": behaviour.clock,
        "period": repr(behaviour.period),
        "link_hello": _link_hello(machine, design_path, behaviour.period),
        "depth": behaviour.depth,
        "clock_param": (f", [[maybe_unused]] const ::fsc::Clock<{behaviour.depth}>& fsc_clock"
                        if behaviour.clock else "")
        + (", [[maybe_unused]] int fsc_leaf" if behaviour.ends else ""),  # state.done
        "clock_arg": (", fsc_clock" if behaviour.clock else "")
        + (", leaf" if behaviour.ends else ""),
        "entry_names": ", ".join(f"entry_step_{d}, entry_time_{d}"
                                 for d in range(behaviour.depth)),
        "chunks": [{"first": c[0]["index"], "last": c[-1]["index"], "leaves": c}
                   for c in chunks],
        "chunk_size": STEP_CHUNK,
        "sites_placeholder": SITES_PLACEHOLDER,
        "robot": robot,
        "actions": actions["decls"],
        "used_actions": [a for a in actions["decls"] if a["id"] in used],
        "actions_header": actions["header"],
        "includes": [str(i) for i in _profile_codegen(profile).get("includes", [])],
        "functions": _functions(profile, lang),
        "constants": [{"id": c.id, "expr": c.expr} for c in machine.constants],
        "templates": dict(target.templates),
        "target": {"name": label(target.name), "description": label(target.description)},
        "condition_prelude": _condition_prelude(target),
    }


def _link_hello(machine: Machine, design_path: Path | None, period: float) -> dict:
    """The hello line of the live link (SPEC section 9) as a Python and as a C++ string
    literal: computed here, with the SHA-256 of the design file, so the generated controller
    says which design it was built from without reading it."""
    from fsc.link.protocol import hello_for

    text = _guarded_json(hello_for(machine, file=design_path, period=period))
    # Python: pieces of at most ~80 characters (cut after a comma, which only JSON's own
    # structure holds here), one per line of the generated module
    pieces, piece = [], ""
    for part in text.split(","):
        if piece and len(piece) + len(part) > 80:
            pieces.append(piece)
            piece = ""
        piece += part + ","
    pieces.append(piece[:-1])
    return {"python": "\n".join(repr(p) for p in pieces), "cpp": f'"{_c_string_body(text)}"'}


_JSON_PLAIN = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_. -")


def _guarded_json(value: Any) -> str:
    """``value`` as compact JSON whose strings hold letters, digits and ``_. -`` only, every
    other character written as a ``\\uXXXX`` escape: a machine name (free text) reads back
    exactly, yet the literal holding it spells no code, quote or line break of any target."""
    if isinstance(value, dict):
        return "{" + ",".join(f"{_guarded_json(k)}:{_guarded_json(v)}"
                              for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ",".join(_guarded_json(v) for v in value) + "]"
    if isinstance(value, str):
        return '"' + "".join(c if c in _JSON_PLAIN else json.dumps(c)[1:-1]
                             if ord(c) > 0xFFFF else f"\\u{ord(c):04x}" for c in value) + '"'
    return json.dumps(value)


def _checks(chain: list[dict], leaf: int) -> list[dict]:
    """The transitions a leaf tries in order (its own, then outward), each with the leaf
    active after it; nothing after an unconditional one (it is always taken)."""
    checks = []
    for state in reversed(chain):
        for t in state["transitions"]:
            checks.append({"transition": t,
                           "next_leaf": leaf if t["target_leaf"] < 0 else t["target_leaf"]})
            if t["kind"] == "empty":
                return checks
    return checks


def _own_names(target: Target) -> set[str]:
    """The top-level files and folders a target writes whatever the design is called."""
    names = {o.path.split("/")[0] for o in target.outputs if "{" not in o.path}
    names |= {Path(o.path).stem for o in target.outputs if "{" not in o.path}
    if target.static is not None and target.static.is_dir():
        names |= {p.name for p in target.static.iterdir()} | \
            {p.stem for p in target.static.iterdir()}
    return names


def _condition_prelude(target: Target) -> str:
    """The helpers translated Python conditions call, for modules that run without fsc."""
    if target.conditions != "python":
        return ""
    from fsc.conditions.runtime import python_prelude

    return python_prelude()


# ---- conditions --------------------------------------------------------------------------------

def _context(machine: Machine, profile):
    from fsc.conditions import ConditionContext

    return ConditionContext.for_design(machine, profile)


def _conditions(machine: Machine, profile, target: Target, depth_of: dict[str, int],
                param_exprs: list) -> tuple[dict[str, tuple[str, str]], dict[str, str], object]:
    """(transition id -> (kind, code in the target language), robot field types inferred for a
    design without a platform, the context translations use); raises CodegenError on any
    error. ``state.time``/``state.steps`` read the clock of the transition's source (its
    depth in ``depth_of``); ``param_exprs`` also say how fields are used."""
    from fsc.codegen.behaviour import end_names, state_names
    from fsc.conditions import (
        ConditionAnalysis,
        ConditionError,
        analyse_condition,
        to_cpp,
        to_python,
    )
    from fsc.ends import leaf_indices, uses_ends

    translate = to_cpp if target.conditions == "cpp" else to_python
    context = _context(machine, profile)
    analyses: dict[str, ConditionAnalysis] = {}
    problems = []
    seen: dict[tuple[str, str | None], ConditionAnalysis] = {}  # designs repeat conditions
    for _state, t in machine.all_transitions():
        where = _where(t)
        key = (t.cond, t.lang)
        analysis = seen.get(key)
        if analysis is None:
            analysis = seen[key] = analyse_condition(t.cond, lang=t.lang, context=context)
        for issue in analysis.errors:
            at = dict(where)
            if "column" in at:
                at["column"] += issue.start
            problems.append(error(f"transition {t.id}: {issue.message}", element=t.id, **at))
        if analysis.kind == "raw" and target.conditions == "python":
            # a design file is data: no text of it ever becomes Python code unchecked
            problems.append(error(
                f"transition {t.id} has a raw {t.lang} condition: generated Python runs only "
                "conditions of the condition language; write it in the language instead",
                element=t.id, **where))
        elif analysis.kind == "raw" and t.lang != target.conditions:
            problems.append(error(
                f"transition {t.id} has a raw {t.lang} condition, which the {target.name} "
                f"target cannot run; write it in the condition language instead",
                element=t.id, **where))
        analyses[t.id] = analysis
    if problems:
        raise CodegenError(problems[0].message, problems)
    if context.dynamic and target.conditions == "cpp":
        # C++ needs types: inferred from how each field is used, as the Run panel does
        from fsc.conditions.fields import infer_field_types

        fields = dict(sorted(infer_field_types(
            [a.expr for a in analyses.values() if a.expr is not None]
            + list(param_exprs)).items()))
        context = dataclasses.replace(context, fields=fields)
    else:
        fields = {}
    out = {}
    leaf_index: dict[str, int] | None = None
    for state, t in machine.all_transitions():
        analysis = analyses[t.id]
        if analysis.kind == "empty":
            out[t.id] = ("empty", "")
        elif analysis.kind == "raw":
            out[t.id] = ("raw", analysis.expr_text or analysis.text.strip())
        else:
            # any condition without its tree had errors, and CodegenError was raised above
            assert analysis.expr is not None, f"transition {t.id}: no tree without errors"
            names = state_names(target.conditions, depth_of[state.id])
            if uses_ends(analysis.expr):
                if leaf_index is None:
                    leaf_index = leaf_indices(machine)
                names.update(end_names(target.conditions, state, leaf_index))
            try:
                out[t.id] = ("expr", translate(analysis.expr, context, state_names=names))
            except ConditionError as exc:
                where = _where(t)
                if "column" in where:
                    where["column"] += exc.start
                problem = error(f"transition {t.id}: {exc.message}", element=t.id, **where)
                raise CodegenError(problem.message, [problem]) from None
    return out, fields, context


def _where(t) -> dict:
    if t.source is None:
        return {}
    line, column = t.source.of("cond")
    return {"line": line, "column": column}


# ---- robot and actions ---------------------------------------------------------------------

def _robot(profile, inferred: dict[str, str]) -> dict:
    if profile is not None:
        fields = {name: (f.type, label(f.description), getattr(f, "initial", None))
                  for name, f in profile.fields.items()}
        platform = label(profile.name)
    else:
        fields = {name: (kind, "", None) for name, kind in inferred.items()}
        platform = "(none: fields inferred from the conditions)"
    flat = []
    tree: list[dict] = []
    for name, (kind, description, initial) in fields.items():
        ctype, zero, getter = CTYPES[kind]
        if initial is not None:  # the profile's value before any input sets the field
            zero = _cpp_literal(initial, kind)
        flat.append({"name": name, "type": kind, "ctype": ctype, "zero": zero,
                     "pyinitial": repr(_python_value(initial, kind)), "getter": getter,
                     "description": description})
        level = tree
        parts = name.split(".")
        for part in parts[:-1]:
            node = next((n for n in level if n["name"] == part and n["children"]), None)
            if node is None:
                node = {"name": part, "children": []}
                level.append(node)
            level = node["children"]
        level.append({"name": parts[-1], "field": name, "children": [], "ctype": ctype,
                      "zero": zero, "description": description})
    return {"platform": platform, "fields": flat, "tree": tree, "dynamic": profile is None}


def _actions(machine: Machine, profile, lang: str, behaviour) -> dict:
    """Every action of the platform and the design, each with its parameters (``name``,
    ``type``, ``ctype``): the profile's declaration, or else (no platform) what the design
    gives it, which must then be the same names and types wherever it runs."""
    decls: dict[str, str] = {}
    params: dict[str, list[dict]] = {}
    if profile is not None:
        decls.update({a.id: label(a.description) for a in profile.actions.values()})
        for a in profile.actions.values():
            params[a.id] = [{"name": p.name, "type": p.type, "ctype": CTYPES[p.type][0]}
                            for p in getattr(a, "params", {}).values()]
    for s in machine.all_states():
        for index, a in enumerate(s.actions):
            decls.setdefault(a.id, "")
            if a.id in params and (profile is None or a.id in profile.actions):
                if profile is None and [(p["name"], p["type"]) for p in params[a.id]] != \
                        [(g["name"], g["type"]) for g in behaviour.params[(s.id, index)]]:
                    raise CodegenError(
                        f"action {a.id} is given different parameters in different states; "
                        "without a platform it must take the same names and types everywhere "
                        "(a platform profile declares them)")
                continue
            params[a.id] = [{"name": g["name"], "type": g["type"],
                             "ctype": CTYPES.get(g["type"] or "float", CTYPES["float"])[0]}
                            for g in behaviour.params[(s.id, index)]]
    names = target_names(list(decls), lang, "action")
    codegen = _profile_codegen(profile)
    named = {i: _param_names(params.get(i, []), lang) for i in decls}
    return {
        "decls": [{"id": i, "cls": names[i], "description": d, "params": named[i]}
                  for i, d in decls.items()],
        "names": names,
        # action id -> parameter (as the design spells it) -> its name in the target language
        "params": {i: {p["id"]: p["name"] for p in ps} for i, ps in named.items()},
        "header": str(codegen.get("actions_header", "actions.hpp")),
    }


def _arg_view(arg: dict, target: str) -> dict:
    """One argument of an action call: ``name`` as the design and the record spell it,
    ``target`` as the target language passes it (``renamed``: they differ)."""
    return dict(arg, ctype=CTYPES.get(arg["type"] or "float", CTYPES["float"])[0],
                target=target, renamed=target != arg["name"])


def _param_names(params: list[dict], lang: str) -> list[dict]:
    """Parameters named in the target language (``name``; ``id``: as the design and the
    trace spell it): a keyword there changes like any id (``from`` -> ``from_``), as C++
    passes arguments in order and Python by these names (the record keeps the ids)."""
    names = target_names([p["name"] for p in params], lang, "parameter")
    return [dict(p, id=p["name"], name=names[p["name"]]) for p in params]


def _functions(profile, lang: str) -> list[dict]:
    """The platform's own functions (not abs/min/max): declared in the actions header with
    stubs in the user's actions file, unless their C++ spelling names something qualified
    that a header of ``[codegen] includes`` declares."""
    if profile is None:
        return []
    out = []
    for f in profile.functions.values():
        if f.builtin:
            continue
        params = [{"name": f"a{i}", "ctype": CTYPES[t][0]} for i, t in enumerate(f.params)]
        out.append({"name": f.name, "cpp": f.cpp or f.name, "python": f.python,
                    "declare": re.fullmatch(r"[A-Za-z_]\w*", f.cpp or f.name) is not None,
                    "ctype": CTYPES[f.returns][0], "zero": CTYPES[f.returns][1],
                    "params": params, "description": label(f.description),
                    "pyname": target_names([f.name], lang, "function")[f.name]})
    return out


def _profile_codegen(profile) -> dict:
    """The profile's ``[codegen]`` table (extra keys such as ``actions_header``)."""
    if profile is None:
        return {}
    for attribute in ("codegen", "extra"):
        value = getattr(profile, attribute, None)
        if isinstance(value, dict):
            return value.get("codegen", value) if attribute == "extra" else value
    return {}
