"""Drive an exported SCXML document on Qt SCXML (PySide6-Addons), the engine nobody here wrote.

The host contract of docs/scxml.md, done from Python: assign ``robot`` in the ECMAScript data
model, raise ``fsc.step``, let Qt run the macrostep, and collect the ``fsc.action.*`` and
``fsc.transition.*`` events the document sends out. PySide6 6.12 cannot bind
``QScxmlStateMachine.connectToEvent`` (every call raises ValueError), so the events are taken
through Qt's own QML wrapper of it, ``EventConnection`` from the ``QtScxml`` QML module.
"""

from __future__ import annotations

from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QObject, QUrl, Slot
from PySide6.QtQml import QQmlComponent, QQmlEngine
from PySide6.QtScxml import QScxmlStateMachine
from PySide6.QtWidgets import QApplication

from fsc.model import Machine

_CONNECTION = b"""import QtQml
import QtScxml
EventConnection {
    stateMachine: machine
    events: ["fsc.action", "fsc.transition"]
    onOccurred: (event) => sink.occurred(event.name)
}
"""


def application() -> QApplication:
    """The process's Qt application (a QApplication, so GUI tests in the same run work)."""
    return QApplication.instance() or QApplication([])


class _Sink(QObject):
    def __init__(self) -> None:
        super().__init__()
        self.events: list[str] = []

    @Slot(str)
    def occurred(self, name: str) -> None:
        self.events.append(name)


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


class QtScxmlRun:
    """One exported document running on a QScxmlStateMachine."""

    def __init__(self, document: bytes, machine: Machine) -> None:
        self.app = application()
        self.order = {s.id: i for i, s in enumerate(machine.all_states())}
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
        return sorted(names, key=lambda n: self.order.get(n, -1))

    def step(self, robot: dict) -> dict:
        """One planner step; returns SPEC section 7's trace line."""
        active = self.active()
        self.machine.dataModel().setScxmlProperty("robot", nest(robot), "")
        self.sink.events.clear()
        self.stable = 0
        self.machine.submitEvent("fsc.step")
        self._settle()
        actions = [e[len("fsc.action."):] for e in self.sink.events
                   if e.startswith("fsc.action.")]
        taken = [e[len("fsc.transition."):] for e in self.sink.events
                 if e.startswith("fsc.transition.")]
        assert len(taken) <= 1, taken
        record = {"step": self.count, "state": active[-1] if active else None,
                  "active": active, "actions": actions,
                  "transition": taken[0] if taken else None}
        self.count += 1
        return record

    def close(self) -> None:
        self.machine.stop()
        for obj in (self.connection, self.engine, self.machine):
            obj.deleteLater()
        self.app.processEvents()
