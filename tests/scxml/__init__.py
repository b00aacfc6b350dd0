"""SCXML export/import tests and the Qt SCXML differential test."""
