"""The three golden passes (DESIGN.md "Goldens"): ``gbuffer``, ``book`` and ``pbr``."""
