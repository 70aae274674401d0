"""The policies' single source of defaults and the validation of fixture [compare] tables."""
import pytest

from reference.harness import options
from reference.harness.options import CompareOptionsError


def test_every_pass_has_gates_and_each_default_is_justified():
    for p in options.PASSES:
        policy = options.resolve({}, p)
        assert policy.gates and not policy.overrides
        for g in policy.gates:
            assert g.threshold is not None and g.why and g.unit
            assert g.passes(g.best)                           # a perfect match always passes
        for param in options.DEFAULT_PARAMS[p].values():
            assert param.lo <= param.value <= param.hi and param.why


def test_override_threshold_param_and_disable():
    compare = {"book": {"ssim": 0.9, "tolerance": 0.01, "max_abs_error_stable": False}}
    policy = options.resolve(compare, "book", "x.toml")
    gates = {g.metric: g for g in policy.gates}
    assert gates["ssim"].threshold == 0.9 and policy.params["tolerance"] == 0.01
    assert gates["max_abs_error_stable"].threshold is None
    assert gates["max_abs_error_stable"].passes(99.0)         # disabled: shown, never gating
    assert policy.overrides == compare["book"]


def test_defaults_are_not_mutated_by_overrides():
    default = {g.metric: g for g in options.DEFAULT_GATES["book"]}["ssim"].threshold
    options.resolve({"book": {"ssim": 0.5}}, "book")
    assert {g.metric: g for g in options.resolve({}, "book").gates}["ssim"].threshold == default != 0.5


@pytest.mark.parametrize("compare, needle", [
    ({"book": {"ssimm": 0.9}}, "Did you mean 'ssim'"),
    ({"bok": {}}, "Did you mean 'book'"),
    ({"book": {"ssim": "high"}}, "expected a finite number"),
    ({"book": {"ssim": True}}, "expected a finite number"),
    ({"book": {"ssim": 1.5}}, "expected a value in [0.0, 1.0]"),
    ({"gbuffer": {"depth_tolerance": -1}}, "expected a value in"),
    ({"gbuffer": {"uv_tolerance": float("nan")}}, "expected a finite number"),
    ({"passes": ["gbuffer", "pbr"]}, "needs a [pbr] table"),
    ({"passes": []}, "non-empty list"),
    ({"pbr": {"alpha": 0.01}}, "has no [pbr] table"),
    ({"book": 3}, "expected a table"),
])
def test_bad_compare_tables_name_file_key_and_fix(compare, needle):
    with pytest.raises(CompareOptionsError) as exc:
        options.validate(compare, has_pbr=False, source="tests/scenes/bad.toml")
    msg = str(exc.value)
    assert "tests/scenes/bad.toml" in msg and needle in msg
    assert isinstance(exc.value, ValueError)


def test_pbr_parameters_are_range_checked():
    with pytest.raises(CompareOptionsError, match=r"pbr.alpha: expected a value in"):
        options.validate({"pbr": {"alpha": 0.0}}, has_pbr=True, source="x.toml")


def test_active_passes():
    assert options.active_passes({}, False) == ["gbuffer", "book"]
    assert options.active_passes({}, True) == ["gbuffer", "book", "pbr"]
    assert options.active_passes({"passes": ["pbr", "book"]}, True) == ["book", "pbr"]
