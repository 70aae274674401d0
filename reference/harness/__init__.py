"""The golden-image harness: every scene fixture rendered by ``impl`` and compared with its
Mitsuba goldens, per pass, under a declared policy, with HTML reports.

``options``  default policies (one place) and ``[compare]`` validation
``compare``  the metric panel and the pass/fail decision of one scene x pass
``images``   report pictures (colour maps, PNG through OpenImageIO)
``report``   the Jinja2 pages (index, per scene, chapters) and results.json
``records``  the typed records the pages and results.json are made of
``cache``    the one cache (scene loads, renders, golden reads per worker)
``bookkeeping``  xdist parts and their merge, the empty-session rules, the exit status
``plugin``   the pytest plugin (registered by tests/conftest.py)
"""
