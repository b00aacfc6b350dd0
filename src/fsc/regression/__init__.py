"""Traces as regression tests: a saved run replayed on the design must run the same way.

:mod:`.testfile` reads and writes the saved test (SPEC section 7 records plus each step's
``inputs``) and finds a design's tests by convention (``NAME.tests/``); :mod:`.replay` refuses
a test that belongs elsewhere, replays the rest and names the first step that differs;
:mod:`.junit` writes the outcomes for CI.
"""

from fsc.regression.junit import junit_xml
from fsc.regression.replay import FAILED, PASSED, REFUSED, Mismatch, TestOutcome, replay
from fsc.regression.testfile import (
    InputRecorder,
    RecordedTest,
    TestFileError,
    find_tests,
    folder_of_tests,
    read_test,
    recorder_for,
    saved_test_lines,
    write_test,
)

__all__ = ["FAILED", "PASSED", "REFUSED", "InputRecorder", "Mismatch", "RecordedTest",
           "TestFileError", "TestOutcome", "find_tests", "folder_of_tests", "junit_xml",
           "read_test", "recorder_for", "replay", "saved_test_lines", "write_test"]
