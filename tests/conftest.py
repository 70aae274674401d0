"""Test-suite wiring: the golden-image harness plugin (reference/harness/plugin.py) turns
every fixture in tests/scenes/ into golden tests and writes the reports in reports/."""
pytest_plugins = ["reference.harness.plugin"]
