"""The workflow's JSON schema and the typed config readers agree (issue 29).

Every block of the workflow config is read by a frozen settings object whose ``from_dict``
refuses an unknown key, naming the block and the key and listing the allowed ones
(``undulate_shared.validation.reject_unknown_keys``); the schema
(``workflow/schemas/config.schema.yaml``) refuses the same keys when the workflow starts.
For every block with a typed reader this test asks the reader which keys it accepts (it
feeds it an unknown key and reads the allowed list of the message) and checks that they are
the schema's property names, and that each settings field's type and default agree with the
schema's property.  A key added to one side and not the other fails here.

The solver's overrides (``ib_solver`` ``$defs/overrides``) are read by
``ib_solver.run.config.merge`` against ``DEFAULTS`` (a nested mapping, the same refusal);
they are checked the same way, their defaults against the schema's types.
"""

from __future__ import annotations

import copy
import dataclasses
import re
from pathlib import Path

import jsonschema
import pytest
import yaml

from comparison.config import (
    ComparisonConfig,
    ReducedSettings,
    Resolved3DSettings,
    ResolvedSettings,
    WakeSettings,
)
from comparison.elongated_body import ElongatedBodySettings
from comparison.ranking_config import RankingSettings
from ib_solver.run.config import DEFAULTS, merge
from kinematics.alpha import AlphaSettings
from kinematics.config import GaitOutputSettings, KinematicsConfig, TableSettings
from kinematics.optimise import OptimiseSettings
from reduced_model import config as rm_config
from undulate_shared.validation import ParameterError

REPO = Path(__file__).resolve().parents[1]
SCHEMA_PATH = REPO / "workflow" / "schemas" / "config.schema.yaml"
SCHEMA = yaml.safe_load(SCHEMA_PATH.read_text())
PROBE = "__probe__"

# ---------------------------------------------------------------- the typed readers
# Each reader reads one whole section; a block is the section (path ()) or a mapping in it.
READERS = {
    "kinematics": KinematicsConfig.from_dict,
    "reduced_model": rm_config.read_section,
    "comparison": ComparisonConfig.from_dict,
    "ranking": RankingSettings.from_dict,
    # ranking.chain is read when the study's chains are built (on comparison.reduced)
    "ranking.chain": lambda d: RankingSettings.from_dict(d).reduced(None),
    "ib_solver.overrides": lambda d: merge(DEFAULTS, d),
}

#: The top-level keys of the schema: the reader of each, or why it has none.
SECTIONS = {
    "results_dir": None,      # one string (Snakefile: RESULTS), the schema's type is all
    "kinematics": "kinematics",
    "reduced_model": "reduced_model",
    # the envelope (common, eel, cases.<name>) is read in several places of comparison
    # (solver_runs, resolved); every mapping in it is a set of solver overrides, read as
    # "ib_solver.overrides" below and checked at workflow start (test_config_checks.py)
    "ib_solver": None,
    "comparison": "comparison",
    "ranking": "ranking",
}

# (reader, path inside its section, the schema node's path, the message's block name,
#  the settings classes whose fields are the block's keys -- for types and defaults)
BLOCKS = [
    ("kinematics", (), ("kinematics",), "kinematics", [OptimiseSettings]),
    ("kinematics", ("optimise",), ("kinematics", "optimise"), "kinematics.optimise",
     [OptimiseSettings]),
    ("kinematics", ("alpha",), ("kinematics", "alpha"), "kinematics.alpha", [AlphaSettings]),
    ("kinematics", ("alpha_table",), ("kinematics", "alpha_table"), "kinematics.alpha_table",
     [TableSettings]),
    ("kinematics", ("gaits",), ("kinematics", "gaits"), "kinematics.gaits",
     [GaitOutputSettings]),
    ("reduced_model", (), ("reduced_model",), "reduced_model", []),
    *[("reduced_model", (name,), ("reduced_model", name), f"reduced_model.{name}", [cls])
      for name, cls in rm_config.SETTINGS.items()],
    ("comparison", (), ("comparison",), "comparison", [ComparisonConfig]),
    ("comparison", ("resolved",), ("comparison", "resolved"), "comparison.resolved",
     [ResolvedSettings]),
    ("comparison", ("resolved_3d",), ("comparison", "resolved_3d"), "comparison.resolved_3d",
     [Resolved3DSettings]),
    ("comparison", ("reduced",), ("comparison", "reduced"), "comparison.reduced",
     [ReducedSettings]),
    ("comparison", ("wake",), ("comparison", "wake"), "comparison.wake", [WakeSettings]),
    ("ranking", (), ("ranking",), "ranking", [RankingSettings]),
    ("ranking", ("elongated_body",), ("ranking", "elongated_body"), "ranking.elongated_body",
     [ElongatedBodySettings]),
    ("ranking.chain", ("chain",), ("ranking", "chain"), "ranking.chain", [ReducedSettings]),
    ("ib_solver.overrides", (), ("ib_solver", "$defs", "overrides"), "config", []),
    *[("ib_solver.overrides", (k,), ("ib_solver", "$defs", "overrides", k), k, [])
      for k, v in DEFAULTS.items() if isinstance(v, dict)],
]
IDS = [".".join(b[2]) for b in BLOCKS]


def _resolve(node: dict) -> dict:
    """``node`` with its ``$ref`` (a JSON pointer into the schema) followed."""
    while "$ref" in node:
        target = SCHEMA
        for part in node["$ref"].removeprefix("#/").split("/"):
            target = target[part]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def _schema_node(path: tuple) -> dict:
    """The schema of the block at ``path``: ``("comparison", "resolved")`` is
    ``properties.comparison.properties.resolved``; ``$defs`` steps are taken as they are."""
    node, it = _resolve(SCHEMA), iter(path)
    for part in it:
        node = _resolve(node[part] if part == "$defs" else node["properties"][part])
        if part == "$defs":
            node = _resolve(node[next(it)])
    return node


def _accepted(reader: str, inner: tuple) -> tuple[str, set[str]]:
    """The block the reader names and the keys it accepts at ``inner``: from the message
    refusing an unknown key there."""
    cfg: dict = {PROBE: 1}
    for key in reversed(inner):
        cfg = {key: cfg}
    with pytest.raises(ParameterError) as err:
        READERS[reader](cfg)
    m = re.fullmatch(rf"unknown key\(s\) for ([\w.]+): {PROBE}; allowed: (.*)", str(err.value))
    assert m, f"the reader's message does not name the block and the key: {err.value}"
    return m.group(1), set(m.group(2).split(", "))


def test_every_section_of_the_schema_is_accounted_for():
    assert set(SCHEMA["properties"]) == set(SECTIONS)
    for reader in filter(None, SECTIONS.values()):
        assert any(b[0] == reader and b[1] == () for b in BLOCKS), reader


@pytest.mark.parametrize("reader, inner, path, where, classes", BLOCKS, ids=IDS)
def test_schema_keys_are_the_readers_keys(reader, inner, path, where, classes):
    named, accepted = _accepted(reader, inner)
    assert named == where
    props = set(_schema_node(path)["properties"])
    assert props == accepted, (f"{where}: only in the schema {sorted(props - accepted)}, "
                               f"only in the reader {sorted(accepted - props)}")


# ---------------------------------------------------------------- types and defaults
_ANNOTATION_TYPES = {"int": "integer", "float": "number", "bool": "boolean", "str": "string",
                     "tuple": "array", "list": "array", "dict": "object", "None": "null"}


def _annotation_types(annotation) -> set[str]:
    """JSON types of a field annotation (``"float | None"`` -> number, null); any other
    name (a settings class) is an object."""
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__",
                                                                  str(annotation))
    return {_ANNOTATION_TYPES.get(part.strip().split("[")[0], "object")
            for part in text.split("|")}


def _json_type(value) -> str:
    for kind, name in ((bool, "boolean"), (int, "integer"), (float, "number"), (str, "string"),
                       (type(None), "null")):
        if isinstance(value, kind):
            return name
    raise TypeError(value)


def _schema_types(prop: dict) -> set[str] | None:
    prop = _resolve(prop)
    if "type" in prop:
        return {prop["type"]} if isinstance(prop["type"], str) else set(prop["type"])
    if "enum" in prop:
        return {_json_type(v) for v in prop["enum"]}
    if "properties" in prop or "additionalProperties" in prop:
        return {"object"}
    return None


def _json_value(value):
    """A default as YAML would give it: tuples as lists (recursively)."""
    if isinstance(value, tuple | list):
        return [_json_value(v) for v in value]
    if isinstance(value, dict):
        return {k: _json_value(v) for k, v in value.items()}
    return value


def _default(f: dataclasses.Field):
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return dataclasses.MISSING


@pytest.mark.parametrize("reader, inner, path, where, classes", BLOCKS, ids=IDS)
def test_schema_types_and_defaults_are_the_readers(reader, inner, path, where, classes):
    props = _schema_node(path)["properties"]
    checked = 0
    for cls in classes:
        for f in dataclasses.fields(cls):
            if f.name not in props:
                continue                  # a field the block sets elsewhere (kinematics)
            prop = _resolve(props[f.name])
            types = _schema_types(prop)
            if types is not None:
                assert _annotation_types(f.type) == types, (where, f.name, f.type, types)
            value = _default(f)
            if value is dataclasses.MISSING or dataclasses.is_dataclass(value):
                continue                  # a block of its own: its fields are checked there
            jsonschema.Draft202012Validator(prop).validate(_json_value(value))
            checked += 1
    if reader == "ib_solver.overrides":   # the solver's defaults are a nested mapping
        node = DEFAULTS
        for key in inner:
            node = node[key]
        for key, value in node.items():
            if not isinstance(value, dict):
                jsonschema.Draft202012Validator(props[key]).validate(_json_value(value))
                checked += 1
    assert checked or not classes, f"{where}: nothing compared"


def test_reduced_model_defaults_pass_their_own_checks():
    # the defaults are the targets' own (what an omitted key gives)
    for name, cls in rm_config.SETTINGS.items():
        assert rm_config.block(name, None) == cls().as_dict()


# ---------------------------------------------------------------- the shipped config files
def _merged(base: dict, over: dict) -> dict:
    """Snakemake's deep update of a config by a further ``--configfile``."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _config(*names: str) -> dict:
    cfg: dict = {}
    for n in ("config.yaml", *names):
        cfg = _merged(cfg, yaml.safe_load((REPO / "config" / n).read_text()))
    return cfg


#: Every config file over the default one (as ``--configfile`` gives it), and the long Gglobal
#: study over the paper's.
STUDIES = [(), *[(p.name,) for p in sorted((REPO / "config").glob("*.yaml"))
                 if p.name != "config.yaml"], ("paper.yaml", "gglobal_long.yaml")]


@pytest.mark.parametrize("names", STUDIES, ids=lambda n: "+".join(("config.yaml", *n)))
def test_shipped_configs_pass_the_schema_and_the_typed_readers(names):
    from snakemake.utils import validate

    cfg = _config(*names)
    validate(copy.deepcopy(cfg), str(SCHEMA_PATH))
    kin = KinematicsConfig.from_dict(cfg["kinematics"])
    rm_config.read_section(cfg.get("reduced_model"))
    cmp = ComparisonConfig.from_dict(cfg.get("comparison"))
    assert cmp.gait_names(cfg["kinematics"]) and set(cmp.gait_names(cfg["kinematics"])) <= set(
        kin.gait_names())
    if cmp.resolved_3d.enabled:
        cmp.gait_names_3d(cfg["kinematics"])
    RankingSettings.from_dict(cfg.get("ranking")).reduced(cmp.reduced)
    # the solver overrides of every run are checked by check_workflow_config
    # (tests/test_config_checks.py::test_shipped_configs_pass_the_checks)
