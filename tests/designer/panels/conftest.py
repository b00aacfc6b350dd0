"""Fixtures of the panel tests: a small striker design in a real Document."""

from __future__ import annotations

import pytest
from panel_helpers import striker

from fsc.designer.document import Document


@pytest.fixture
def doc(qapp):
    return Document(striker())
