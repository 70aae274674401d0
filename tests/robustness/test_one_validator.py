"""Issue 13 (4) / issue 11 (6): every table of a fixture is validated when it is loaded, with
SceneError; [visibility] methods come from one table (keys, defaults, checks, builder, query)."""
from __future__ import annotations

import pytest

from impl.scene import SceneError, load_scene
from impl.scene.visibility_table import METHODS as SPECS
from impl.visibility.select import METHOD_KEYS, METHODS, select_objects
from builders import obj, write_fixture

ROOMS = obj("box", 'group = "hall"\n') + obj("box", 'group = "kitchen"\nposition = [3, 0, 0]\n')
BAD_VISIBILITY = [
    ("cell_size = 1\n", "visibility.method", "nothing (the key is missing)"),
    ('method = "grid"\ncell_size = 0\n', "visibility.cell_size", "0"),
    ('method = "grid"\ncell_size = -1\n', "visibility.cell_size", "-1"),
    ('method = "octtree"\n', "visibility.method", '"octtree"'),
    ('method = "quadtree"\nmax_dpth = 3\n', "visibility.max_dpth", 'the unknown key "max_dpth"'),
    ('method = "frustum"\nvolume = "cone"\n', "visibility.volume", '"cone"'),
    ('method = "frustum"\nexact_clipping = 1\n', "visibility.exact_clipping", "1"),
    ('method = "octree"\nsubdivision = "fixed"\nmax_depth = 20\n', "visibility.max_depth", "20"),
    ('method = "quadtree"\nlooseness = 0.5\n', "visibility.looseness", "0.5"),
    ('method = "grid"\nvolume = "box"\n', "visibility.volume", 'the unknown key "volume"'),
    ('method = "pvs"\nviewpoints = { garage = [[0, 1, 0]] }\n', "visibility.viewpoints.garage", '"garage"'),
    ('method = "pvs"\nviewpoints = { hall = [[0, 1]] }\n', "visibility.viewpoints.hall", "[[0, 1]]"),
    ('method = "pvs"\nresolution = 100000\n', "visibility.resolution", "100000"),
    ('method = "occlusion"\nbatch = 0\n', "visibility.batch", "0"),
    ('method = "grid"\nsplit_static = 1\n', "visibility.split_static", "1"),
    ('method = "frustum"\nsplit_static = true\n', "visibility.split_static", 'the unknown key "split_static"'),
    ('method = "portals"\nviewer_room = "attic"\n', "visibility.viewer_room", '"attic"'),
    ('method = "portals"\n[[visibility.portals]]\nrooms = ["hall", "attic"]\nvertices = [[0, 0, 0], [0, 1, 0], [1, 1, 0]]\n',
     "visibility.portals[0].rooms", '"attic"'),
    ('method = "portals"\n[[visibility.portals]]\nrooms = ["hall", "kitchen"]\nvertices = [[0, 0, 0]]\n',
     "visibility.portals[0].vertices", "[[0, 0, 0]]"),
    ('method = "portals"\n[[visibility.portals]]\nrooms = ["hall", "kitchen"]\nvertices = [[0, 0, 0], [0, 1, 0], [1, 1, 0]]\nopen = "yes"\n',
     "visibility.portals[0].open", '"yes"'),
]


@pytest.mark.parametrize("table, key, got", BAD_VISIBILITY)
def test_bad_visibility_tables_fail_when_the_fixture_is_loaded(tmp_path, table, key, got):
    with pytest.raises(SceneError) as err:
        load_scene(write_fixture(tmp_path, ROOMS + "[visibility]\n" + table))
    assert err.value.key == key and err.value.got == got, str(err.value)


def test_a_good_table_loads_and_overrides_are_checked_the_same_way(tmp_path):
    scene = load_scene(write_fixture(tmp_path, ROOMS + '[visibility]\nmethod = "grid"\ncell_size = 2.0\n'))
    assert scene.visibility == {"method": "grid", "cell_size": 2.0}
    assert select_objects(scene).stats["method"] == "grid"
    with pytest.raises(SceneError, match=r"visibility\.cell_size: expected a number > 0"):
        select_objects(scene, cell_size=0)
    with pytest.raises(SceneError, match=r"visibility\.ring: expected an integer in \[0, 16\]"):
        select_objects(scene, ring=-1)


def test_a_grid_of_too_many_cells_is_refused_with_the_key(tmp_path):
    scene = load_scene(write_fixture(tmp_path, ROOMS + '[visibility]\nmethod = "grid"\ncell_size = 1e-9\n'))
    with pytest.raises(ValueError, match=r"visibility\.cell_size: expected a cell edge giving at most"):
        select_objects(scene)


def test_one_table_of_methods():
    assert set(METHODS) == set(SPECS)
    for name, method in METHODS.items():
        assert method.keys is SPECS[name] and METHOD_KEYS[name] == {"method", *SPECS[name]}
        assert callable(method.build) and callable(method.query)


def test_defaults_come_from_the_table(tmp_path):
    """Leaving a key out selects exactly what writing its table default does."""
    body = "".join(obj("box", f'name = "b{i}"\nposition = [{3 * i}, 0, 5]\n') for i in range(6))
    for method in ("grid", "quadtree", "octree", "bsp"):
        scene = load_scene(write_fixture(tmp_path, body + f'[visibility]\nmethod = "{method}"\n', method))
        implicit = select_objects(scene)
        defaults = {k: spec.default for k, spec in SPECS[method].items() if spec.default is not None}
        explicit = select_objects(scene, **defaults)
        assert implicit.indices.tolist() == explicit.indices.tolist()
        assert {k: v for k, v in implicit.stats.items() if not k.endswith("_s") and k != "structure_cached"} == \
               {k: v for k, v in explicit.stats.items() if not k.endswith("_s") and k != "structure_cached"}


@pytest.mark.parametrize("table, key", [
    ("[compare.book]\nssimm = 0.9\n", "compare.book.ssimm"),
    ("[compare.book]\nssim = 1.5\n", "compare.book.ssim"),
    ("[compare]\npasses = []\n", "compare.passes"),
    ("[compare.pbr]\nalpha = 0.01\n", "compare.pbr"),
])
def test_bad_compare_tables_fail_when_the_fixture_is_loaded(tmp_path, table, key):
    from impl.scene.compare_table import CompareOptionsError
    with pytest.raises(CompareOptionsError) as err:
        load_scene(write_fixture(tmp_path, obj() + table))
    assert isinstance(err.value, SceneError) and err.value.key == key, str(err.value)
    assert str(err.value).startswith(str(tmp_path / "scene.toml") + f": {key}: expected ")


def test_the_ssaa_maximum_is_defined_once():
    import inspect

    import impl.__main__ as cli
    import impl.render.pipeline as pipeline
    import impl.scene.sections as sections
    from impl.scene import limits
    assert pipeline.MAX_SSAA is limits.MAX_SSAA and sections.MAX_SSAA is limits.MAX_SSAA
    assert "MAX_SSAA" in inspect.getsource(cli) and "1..8" not in inspect.getsource(cli)
