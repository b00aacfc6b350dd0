"""JUnit XML for CI: one ``<testsuite>`` per design, one ``<testcase>`` per saved test.

A failed replay is a ``<failure>`` (its message the first differing step, its text the
explanation around it); a refused test is an ``<error>`` (it could not be run at all). This is
the form Jenkins, GitLab and GitHub test reporters read.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

from fsc.regression.replay import FAILED, REFUSED, TestOutcome


def junit_xml(suites: Sequence[tuple[str, Sequence[TestOutcome]]]) -> bytes:
    """``suites``: (design file, its outcomes) pairs -> the XML document."""
    root = ET.Element("testsuites")
    total = failures = errors = 0
    for design, outcomes in suites:
        failed = sum(o.status == FAILED for o in outcomes)
        refused = sum(o.status == REFUSED for o in outcomes)
        seconds = sum(o.seconds for o in outcomes)
        suite = ET.SubElement(root, "testsuite", name=design, tests=str(len(outcomes)),
                              failures=str(failed), errors=str(refused),
                              time=f"{seconds:.3f}")
        for o in outcomes:
            case = ET.SubElement(suite, "testcase", name=o.test.name, classname=design,
                                 file=str(o.test.path), time=f"{o.seconds:.3f}")
            if o.status == FAILED:
                failure = ET.SubElement(case, "failure", message=o.message(), type="mismatch")
                failure.text = "\n".join(o.explain_lines())
            elif o.status == REFUSED:
                ET.SubElement(case, "error", message=o.message(), type="refused")
        total += len(outcomes)
        failures += failed
        errors += refused
    root.set("tests", str(total))
    root.set("failures", str(failures))
    root.set("errors", str(errors))
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
