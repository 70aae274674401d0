"""The three golden passes (docs/ARCHITECTURE.md, "Goldens"; files: reference.goldens.GOLDEN_FILES): ``gbuffer``, ``book`` and ``pbr``."""
