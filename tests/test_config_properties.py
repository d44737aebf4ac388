"""Property tests of the config loader (issue 15, section 6), with hypothesis.

* Random valid configs load: every numeric key of the shipped scenarios drawn inside the
  range its model declares (ge/gt/le/lt), the rest as shipped; the loaded model dumps and
  validates back to itself.
* Random corruptions never give a traceback: a value of the wrong kind or out of range at
  any key or in place of any section, an unknown key at any depth, a top-level key removed, bytes spliced into the
  file, the file cut short or a line repeated.  ``terratire run`` on it exits 2 with one
  line on stderr and no run directory, before any simulation; a corruption that passes
  every check (a comment hit, an optional key cut) is allowed.

A few seconds in all: modest max_examples, no deadline (the first load imports the models).
"""
import math
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.configuration import set_hypothesis_home_dir

from terratire.cli import main as cli
from terratire.engine import config
from terratire.engine.config import load_scenario, scenario_path

# hypothesis' caches (unicode data, constants) outside the checkout, not in a .hypothesis folder in it
set_hypothesis_home_dir(Path(tempfile.gettempdir()) / "terratire-hypothesis")

SCENARIOS = ["plate_load", "rolling_ltx", "static_load_ltx", "multipass_rigid"]
CORRUPTED = ["plate_load", "rolling_ltx"]           # the corruption tests run the CLI: two kinds keep them quick
SETTINGS = dict(max_examples=20, deadline=None, database=None,        # no .hypothesis folder in the checkout
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def _leaves(data, path=()):
    """(dotted path, value) of every scalar leaf of a resolved config."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _leaves(v, path + (str(k),))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _leaves(v, path + (str(i),))
    else:
        yield ".".join(path), data


RESOLVED = {name: load_scenario(name)[1] for name in SCENARIOS}
SHIPPED = {name: yaml.safe_load(scenario_path(name).read_text()) for name in SCENARIOS}


def _field_of(model, parts):
    """The pydantic field a dotted path of a resolved config ends in (None if not found)."""
    import typing

    field = None
    for part in parts:
        if part.isdigit():
            continue
        if model is None or part not in getattr(model, "model_fields", {}):
            return None
        field = model.model_fields[part]
        model = None
        for arg in [field.annotation, *typing.get_args(field.annotation)]:
            for sub in [arg, *typing.get_args(arg)]:
                if isinstance(sub, type) and issubclass(sub, config.Strict):
                    model = sub
    return field


def _bounds(field):
    lo = hi = None
    lo_open = hi_open = False
    for m in field.metadata:
        for name, attr, is_lo, is_open in (("Gt", "gt", True, True), ("Ge", "ge", True, False),
                                           ("Lt", "lt", False, True), ("Le", "le", False, False)):
            if type(m).__name__ == name:
                if is_lo:
                    lo, lo_open = getattr(m, attr), is_open
                else:
                    hi, hi_open = getattr(m, attr), is_open
    return lo, lo_open, hi, hi_open


# numeric keys that may take any value in their declared range: the cross-field checks
# (C_s < C, kappa < kappa2 < lambda, tread < radius, the O'Sullivan-Robertson yield line)
# and the run-time checks (path, memory, sub-steps) are left alone
FREE = ("drivers.vertical_load_n", "drivers.slip_ratio", "drivers.slip_angle_deg", "drivers.camber_deg",
        "drivers.height_approach_m_s", "soil.shear.", "soil.bekker.", "soil.layers.0.froehlich_nu",
        "soil.layers.0.saturation", "stress.cutoff", "load.unload_fraction", "load.hold_s", "load.rest_s",
        "ground.", "contact.penalty", "contact.grahn", "start_clearance_m", "passes")


def _free_numeric(name):
    model = config.SCENARIO_KINDS[RESOLVED[name]["kind"]]
    out = []
    for key, value in _leaves(RESOLVED[name]):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not any(f in key for f in FREE):
            continue
        field = _field_of(model, key.split("."))
        if field is not None:
            out.append((key, value, _bounds(field)))
    return out


FREE_KEYS = {name: _free_numeric(name) for name in SCENARIOS}


@st.composite
def valid_overrides(draw, name):
    keys = FREE_KEYS[name]
    chosen = draw(st.lists(st.sampled_from(keys), min_size=1, max_size=6, unique_by=lambda k: k[0]))
    out = []
    for key, value, (lo, lo_open, hi, hi_open) in chosen:
        if isinstance(value, int):
            lo_i = -1000 if lo is None else math.floor(lo) + (1 if lo_open and float(lo).is_integer() else 0)
            hi_i = 1000 if hi is None else math.ceil(hi) - (1 if hi_open and float(hi).is_integer() else 0)
            v = draw(st.integers(max(lo_i, -1000), min(hi_i, 1000)))
        else:
            v = draw(st.floats(-1e6 if lo is None else lo, 1e6 if hi is None else hi, exclude_min=lo_open,
                               exclude_max=hi_open, allow_nan=False, allow_infinity=False,
                               # after ti.init the process treats subnormals as zero (FTZ/DAZ): 5e-324 > 0 fails
                               allow_subnormal=False))
        out.append(f"{key}={v!r}")
    return out


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_scenario_has_free_keys(name):
    assert len(FREE_KEYS[name]) >= 3, FREE_KEYS[name]


@pytest.mark.parametrize("name", SCENARIOS)
def test_random_valid_configs_load(name):
    @settings(**SETTINGS)
    @given(valid_overrides(name))
    def check(overrides):
        model, resolved = load_scenario(name, overrides)
        for item in overrides:
            key, text = item.split("=", 1)
            got = resolved
            for part in key.split("."):
                got = got[int(part)] if isinstance(got, list) else got[part]
            assert float(got) == float(text)
        again = config.validate(type(model), resolved, "<round trip>")
        assert again == model

    check()


# --------------------------------------------------------------------------- corruptions
BAD_VALUES = st.one_of(
    st.sampled_from([".nan", ".inf", "-.inf", "1e300", "-1e300", "-1", "0", "true", "null", "[]", "{}", "[1, 2]",
                     "{a: 1}", "abc", "''", "1e-300", "2000000000000"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12))


class Loaded(Exception):
    """backend.init reached: the corrupted input passed every check (allowed: a comment hit, an optional key)."""


@pytest.fixture
def no_simulation(monkeypatch):
    from terratire.engine import backend

    def loaded(*a, **k):
        raise Loaded()

    monkeypatch.setattr(backend, "init", loaded)


def _refused_in_one_line(target, overrides, out, capsys):
    """``terratire run`` on the input exits 2 with one line and no run directory, or the input
    passes every check and reaches the backend (then it is no corruption)."""
    capsys.readouterr()
    try:
        rc = cli(["run", str(target), "--out", str(out)] + [a for o in overrides for a in ("--set", o)])
    except Loaded:
        return
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert not out.exists()


@pytest.mark.parametrize("name", CORRUPTED)
def test_a_bad_value_anywhere_is_one_line(name, tmp_path, capsys, no_simulation):
    leaves = [k for k, _ in _leaves(RESOLVED[name])]
    # whole sections too (soil.bekker=5), and the scenario-level drivers block a wheel run consumes
    sections = sorted({".".join(k.split(".")[:n]) for k in leaves for n in range(1, k.count(".") + 1)})
    keys = leaves + sections + ["drivers"]

    @settings(**SETTINGS)
    @given(st.sampled_from(keys), BAD_VALUES)
    def check(key, text):
        _refused_in_one_line(name, [f"{key}={text}"], tmp_path / "out", capsys)

    check()


@pytest.mark.parametrize("name", CORRUPTED)
def test_an_unknown_or_missing_key_is_one_line(name, tmp_path, capsys, no_simulation):
    sections = sorted({k.rsplit(".", 1)[0] for k, _ in _leaves(RESOLVED[name]) if "." in k})
    top = sorted(SHIPPED[name])

    @settings(**SETTINGS)
    @given(st.sampled_from(sections + [""]), st.from_regex(r"[a-z][a-z_]{0,12}", fullmatch=True), st.sampled_from(top))
    def check(section, key, drop):
        _refused_in_one_line(name, [f"{section + '.' if section else ''}{key}x=1"], tmp_path / "out", capsys)
        data = dict(SHIPPED[name])
        data.pop(drop)
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(data))
        _refused_in_one_line(path, [], tmp_path / "out", capsys)

    check()


@pytest.mark.parametrize("name", CORRUPTED)
def test_a_damaged_file_is_one_line(name, tmp_path, capsys, no_simulation):
    raw = scenario_path(name).read_bytes()
    # the shipped file refers to soils and tires by name; resolved there, so the copy may live anywhere
    data = yaml.safe_load(raw)
    for key in ("soil", "tire"):
        if isinstance(data.get(key), str) and not data[key].endswith((".tir", ".rdf")):
            ref = Path(data[key])
            if not ref.is_absolute() and (scenario_path(name).parent / ref).is_file():
                raw = raw.replace(data[key].encode(), str((scenario_path(name).parent / ref).resolve()).encode())

    @settings(**SETTINGS)
    @given(st.sampled_from(["splice", "cut", "repeat"]), st.integers(0, len(raw)), st.binary(min_size=1, max_size=8))
    def check(how, at, junk):
        if how == "splice":
            text = raw[:at] + junk + raw[at:]
        elif how == "cut":
            text = raw[:at]
        else:                                    # a line repeated (a duplicate key unless it is a list item)
            lines = raw.splitlines(keepends=True)
            k = at % max(1, len(lines))
            text = b"".join(lines[: k + 1] + lines[k:])
        path = tmp_path / "damaged.yaml"
        path.write_bytes(text)
        _refused_in_one_line(path, [], tmp_path / "out", capsys)

    check()
