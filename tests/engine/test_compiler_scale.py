"""The engine's step function for a huge design compiles in time linear in its states: no
scope of the generated source holds more than a chunk of nested functions (80,000 states in
one scope of 2,500 chunks took 78 s to compile), and nothing nests with the state count."""

from __future__ import annotations

import ast

from fsc.engine.compiler import CHUNK, generate
from fsc.engine.plan import build_plan
from fsc.model import Machine, State, Transition


def test_no_scope_holds_more_than_a_chunk_of_functions():
    n = 2 * CHUNK * CHUNK + 7  # two levels of chunks
    machine = Machine(name="Big", initial="S0", states=[
        State(f"S{i}", transitions=[Transition(f"T{i}", f"S{(i + 1) % n}", "robot.go")])
        for i in range(n)])
    plan = build_plan(machine, {f"T{i}": "_r.go" for i in range(n)})
    source = generate(plan, {}, explain=False, resume=False).source
    tree = ast.parse(source)
    widest = max(sum(isinstance(child, ast.FunctionDef) for child in node.body)
                 for node in ast.walk(tree) if isinstance(node, ast.FunctionDef))
    assert widest <= CHUNK + 3  # the chunks (or leaves) and _step, _get, _put
    table = next(node for node in ast.walk(tree) if isinstance(node, ast.Assign)
                 and isinstance(node.targets[0], ast.Name) and node.targets[0].id == "_table")
    assert _depth(table) < 10  # not a chain of one "+" per chunk
    leaves = [node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)
              and node.name[:2] == "_f" and node.name[2:].isdigit()]
    assert len(leaves) == n


def _depth(node: ast.AST) -> int:
    children = list(ast.iter_child_nodes(node))
    return 1 + max((_depth(c) for c in children), default=0)
