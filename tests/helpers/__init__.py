"""Shared test helpers: random designs (machines.py), random conditions (conditions.py)."""
