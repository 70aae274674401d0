"""reference: golden images of every scene fixture rendered by Mitsuba 3.9.1.

Independent of ``impl``'s math and renderer (only ``impl.scene`` is imported): the camera,
transforms and the book's shading model are written here a second time, from the book and
the contracts, so that agreement between the two implementations means something.

Reading API: :mod:`reference.goldens`; CLI: ``python -m reference render ...``.
"""
