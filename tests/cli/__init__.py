"""Tests of the CLI commands.

A package, so that its test_slip.py may share its name with tests/analysis/test_slip.py.
"""
