"""The golden-image harness: every scene fixture rendered by ``impl`` and compared with its
Mitsuba goldens, per pass, under a declared policy, with HTML reports.

``options``  default policies (one place) and ``[compare]`` validation
``compare``  the metric panel and the pass/fail decision of one scene x pass
``images``   report pictures (colour maps, PNG through OpenImageIO)
``report``   the Jinja2 pages (index, per scene, chapters) and results.json
``plugin``   the pytest plugin (registered by tests/conftest.py)
"""
