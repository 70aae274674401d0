"""Differential scene fuzzer: ``python -m reference fuzz --count N --seed S --out DIR``.

Draws random valid fixtures from the whole fixture schema (:mod:`.random_fixtures`), renders each
with impl and with Mitsuba (the golden passes of :mod:`reference.render_golden`, written to a
temporary golden folder), judges it with the harness's own policies (:mod:`.judge`), shrinks
every failure greedily (:mod:`.shrink`) and writes the fixture, the shrunk fixture and their
scene pages (:mod:`.run`).
"""
