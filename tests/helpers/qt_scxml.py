"""Drive an exported SCXML document on Qt SCXML (PySide6-Addons), the engine nobody here wrote.

The host contract of docs/scxml.md, done from Python: assign ``robot`` and ``fsc_now`` in the
ECMAScript data model, raise ``fsc.step``, let Qt run the macrostep, and collect the
``fsc.action.*`` and ``fsc.transition.*`` events the document sends out. PySide6 6.12 cannot
bind ``QScxmlStateMachine.connectToEvent`` (every call raises ValueError), so the events are
taken through Qt's own QML wrapper of it, ``EventConnection`` from the ``QtScxml`` QML module.

The host reads three things from the document itself: the order of its states (for the
``active`` chain), ``fsc:period`` (``now(k) = k * period`` when no time is given) and, for each
leaf, the declared types of its actions' ``<param>``s (``fsc:type``): ECMAScript has one number
type, and Qt hands an integral double over as an int.
"""

from __future__ import annotations

from lxml import etree
from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QObject, QUrl, Slot
from PySide6.QtQml import QJSValue, QQmlComponent, QQmlEngine
from PySide6.QtScxml import QScxmlStateMachine
from PySide6.QtWidgets import QApplication

from fsc.io.scxml import FSC_NS, SCXML_NS

TIME_KEY = "@time"

_CONNECTION = b"""import QtQml
import QtScxml
EventConnection {
    stateMachine: machine
    events: ["fsc.action", "fsc.transition"]
    onOccurred: (event) => sink.occurred({name: event.name, data: event.data})
}
"""

DEFAULT_PERIOD = 0.01
"""SPEC 8.1: the period of a design without a platform (or a profile without one)."""

_CAST = {"bool": bool, "int": int, "float": float}


def application() -> QApplication:
    """The process's Qt application (a QApplication, so GUI tests in the same run work)."""
    return QApplication.instance() or QApplication([])


class _Sink(QObject):
    def __init__(self) -> None:
        super().__init__()
        self.events: list[tuple[str, dict]] = []

    @Slot("QVariant")
    def occurred(self, event) -> None:
        if isinstance(event, QJSValue):
            event = event.toVariant()
        self.events.append((event["name"], dict(event.get("data") or {})))


def nest(robot: dict) -> dict:
    """``{"ball.distance": 1}`` -> ``{"ball": {"distance": 1}}`` (the data model's object)."""
    out: dict = {}
    for key, value in robot.items():
        if isinstance(value, dict):
            value = nest(value)
        parts = key.split(".")
        node = out
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        if isinstance(value, dict) and isinstance(node.get(parts[-1]), dict):
            node[parts[-1]].update(value)
        else:
            node[parts[-1]] = value
    return out


class _Document:
    """What the host reads from the exported document."""

    def __init__(self, data: bytes) -> None:
        root = etree.fromstring(data)
        state = f"{{{SCXML_NS}}}state"
        self.order = {e.get("id"): i for i, e in enumerate(root.iter(state))}
        self.period = float(root.get(f"{{{FSC_NS}}}period", DEFAULT_PERIOD))
        self.decide_act = root.get(f"{{{FSC_NS}}}order") == "decide-act"
        self.sends: dict[str, list[list[tuple[str, str]]]] = {}
        """Leaf id -> per action of its chain, in order: its (param, type)s."""
        for leaf in root.iter(state):
            for transition in leaf.iterchildren(f"{{{SCXML_NS}}}transition"):
                if transition.get(f"{{{FSC_NS}}}role") == "actions":
                    self.sends[leaf.get("id")] = [
                        [(p.get("name"), p.get(f"{{{FSC_NS}}}type"))
                         for p in send.iterchildren(f"{{{SCXML_NS}}}param")]
                        for send in transition.iterchildren(f"{{{SCXML_NS}}}send")]


class QtScxmlRun:
    """One exported document running on a QScxmlStateMachine."""

    def __init__(self, document: bytes, machine=None) -> None:
        self.app = application()
        self.document = _Document(document)
        buffer = QBuffer()
        buffer.setData(QByteArray(document))
        buffer.open(QIODevice.OpenModeFlag.ReadOnly)
        self.machine = QScxmlStateMachine.fromData(buffer)
        errors = [e.toString() for e in self.machine.parseErrors()]
        if errors:
            raise AssertionError("Qt SCXML refused the document:\n" + "\n".join(errors))
        self.sink = _Sink()
        self.engine = QQmlEngine()
        self.engine.rootContext().setContextProperty("sink", self.sink)
        self.engine.rootContext().setContextProperty("machine", self.machine)
        self.component = component = QQmlComponent(self.engine)
        component.setData(_CONNECTION, QUrl())
        self.connection = component.create()
        if self.connection is None:
            raise AssertionError([e.toString() for e in component.errors()])
        # Ours to delete, not the QML garbage collector's (it would drop it mid-run).
        QQmlEngine.setObjectOwnership(self.connection, QQmlEngine.ObjectOwnership.CppOwnership)
        self.stable = 0
        self.machine.reachedStableState.connect(self._stable)
        self.machine.start()
        self._settle()
        self.count = 0
        self.last_time: float | None = None

    def _stable(self) -> None:
        self.stable += 1

    def _settle(self) -> None:
        # Qt runs the macrostep and then the sent events from its event loop: spin it until
        # the machine is stable and nothing new arrives.
        quiet = 0
        for _ in range(200):
            before = len(self.sink.events)
            self.app.processEvents()
            quiet = quiet + 1 if len(self.sink.events) == before and self.stable else 0
            if quiet >= 3:
                return
        raise AssertionError("Qt SCXML did not settle")

    def active(self) -> list[str]:
        names = self.machine.activeStateNames(False)
        return sorted(names, key=lambda n: self.document.order.get(n, -1))

    def step(self, robot: dict, now: float | None = None) -> dict:
        """One planner step; returns SPEC section 7's trace line (with 8.2's ``args``).

        ``now`` is the step's time in seconds (SPEC 8.1), also given as the key ``"@time"``
        of ``robot`` (an inputs line); without either, ``k * period``.
        """
        before = self.active()
        robot = dict(robot)
        given = robot.pop(TIME_KEY, None)
        if now is None:
            now = given if given is not None else self.count * self.document.period
        data_model = self.machine.dataModel()
        data_model.setScxmlProperty("robot", nest(robot), "")
        data_model.setScxmlProperty("fsc_now", float(now), "")
        self.sink.events.clear()
        self.stable = 0
        self.machine.submitEvent("fsc.step")
        self._settle()
        # decide-act: the step's record describes the configuration whose actions ran, the one
        # the step's transition led to
        active = self.active() if self.document.decide_act else before
        sent = [(name[len("fsc.action."):], data) for name, data in self.sink.events
                if name.startswith("fsc.action.")]
        taken = [name[len("fsc.transition."):] for name, _ in self.sink.events
                 if name.startswith("fsc.transition.")]
        assert len(taken) <= 1, taken
        record = {"step": self.count, "state": active[-1] if active else None,
                  "active": active, "actions": [a for a, _ in sent],
                  "transition": taken[0] if taken else None}
        declared = self.document.sends.get(active[-1], []) if active else []
        assert len(declared) == len(sent), (declared, sent)
        if any(declared):
            record["args"] = [{name: _CAST[kind](data[name]) if kind else data[name]
                               for name, kind in params}
                              for params, (_, data) in zip(declared, sent, strict=True)]
        self.count += 1
        return record

    def close(self) -> None:
        self.machine.stop()
        for obj in (self.connection, self.engine, self.machine):
            obj.deleteLater()
        self.app.processEvents()
