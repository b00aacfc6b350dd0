"""The visual designer (PySide6): a document owning the model and an undo stack, a scene that
draws from it, and the panels around it (property browser, object browser, problems panel,
action selector, code editor).

Entry point: :func:`fsc.designer.app.main`. Nothing outside this package imports Qt.
"""
