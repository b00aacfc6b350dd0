"""Golden files: the generated code of the bundled example, examples/striker.fsc, byte for byte.

After an intended change to the templates, regenerate with
``FSC_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/codegen/test_golden.py`` and review the
diff like any other code change.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from fsc.codegen import generate
from fsc.io.fsc_format import read_fsc
from fsc.platform.profile import read_profile

REPO = Path(__file__).parents[2]
GOLDEN = Path(__file__).parent / "golden"
PROFILE = GOLDEN / "soccer.platform.toml"
"""A frozen copy of the built-in soccer profile, so that the profile can grow without
changing these files."""


@pytest.mark.parametrize("target", ["cpp", "python"])
def test_striker_generated_code_matches_golden_files(tmp_path, target):
    design = tmp_path / "striker.fsc"
    shutil.copy(REPO / "examples" / "striker.fsc", design)
    loaded = read_fsc(design)
    out = tmp_path / "out"
    assert loaded.machine.platform == "soccer"
    result = generate(loaded.machine, target, out, design_path=design,
                      profile=read_profile(PROFILE))
    static = result.target.static
    produced = {}
    for path in result.files:
        rel = path.relative_to(out).as_posix()
        if (static / rel).is_file():  # runtime files are copied verbatim, not generated
            assert path.read_bytes() == (static / rel).read_bytes(), rel
        else:
            produced[rel] = path.read_bytes()
    assert produced and len(produced) < len(result.files)
    golden = GOLDEN / target
    if os.environ.get("FSC_UPDATE_GOLDEN"):  # regenerate on purpose, then review the diff
        shutil.rmtree(golden, ignore_errors=True)
        for rel, data in produced.items():
            (golden / rel).parent.mkdir(parents=True, exist_ok=True)
            (golden / rel).write_bytes(data)
    expected = {p.relative_to(golden).as_posix(): p.read_bytes()
                for p in sorted(golden.rglob("*")) if p.is_file()}
    assert sorted(produced) == sorted(expected)
    for rel, data in produced.items():
        assert data.decode() == expected[rel].decode(), f"{target}/{rel} differs from golden"
