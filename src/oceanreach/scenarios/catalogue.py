"""Registered scenarios (scenario files shipped with the package), loading files, and
``--set key.path=value`` overrides.

A registered scenario *is* a scenario file: ``oceanreach show NAME`` prints it, and that file
runs back unchanged with ``oceanreach run my.yaml``.
"""

from __future__ import annotations

import copy
import re
from importlib import resources
from pathlib import Path

import yaml

from oceanreach.scenarios.reading import NotYaml, read_yaml
from oceanreach.scenarios.schema import ScenarioError, Spec, validate

__all__ = ["apply_overrides", "dump", "load", "load_file", "names", "text"]

_FILES = "files"


def _folder():
    return resources.files("oceanreach.scenarios").joinpath(_FILES)


def names() -> list[str]:
    """The registered scenarios, sorted."""
    return sorted(p.name.removesuffix(".yaml") for p in _folder().iterdir() if p.name.endswith(".yaml"))


def text(name: str) -> str:
    """The scenario file of a registered scenario."""
    if name not in names():
        raise ScenarioError(f"scenario {name!r} is not registered; registered: {', '.join(names())} "
                            "(or give the path of a scenario file)")
    return _folder().joinpath(f"{name}.yaml").read_text(encoding="utf-8")


def description(name: str) -> str:
    return str(yaml.safe_load(text(name)).get("description", "")).strip()


def parse(source: str, label: str) -> dict:
    """The document of a scenario file's text (YAML, read within :mod:`~.reading`'s limits)."""
    doc = read_yaml(source, label)
    if doc is None:
        raise ScenarioError(f"{label}: the file is empty; see `oceanreach show double-gyre-kinematic`")
    return doc


def load_file(path, overrides: list[str] = ()) -> tuple[Spec, dict]:
    """A scenario file: its validated :class:`Spec` and the document (overrides applied)."""
    path = Path(path)
    try:
        source = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(
            f"{path}: cannot read the scenario file ({exc.__class__.__name__}: {exc})") from None
    doc = apply_overrides(parse(source, str(path)), overrides)
    return validate(doc, source=str(path)), doc


def load(name_or_path: str, overrides: list[str] = ()) -> tuple[Spec, dict, Path | None]:
    """A registered scenario by name, or a scenario file by path: ``(spec, doc, base)``, with
    ``base`` the folder the file's relative paths start from (None for registered ones)."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.exists():
            raise ScenarioError(f"{name_or_path}: no such scenario file")
        spec, doc = load_file(p, overrides)
        return spec, doc, p.resolve().parent
    doc = apply_overrides(parse(text(name_or_path), name_or_path), overrides)
    return validate(doc, source=name_or_path), doc, None


# ---- overrides ----------------------------------------------------------------------------

_PART = re.compile(r"([^.\[\]]+)|\[(\d+|\*)\]")


def _split(path: str) -> list:
    parts = []
    for name, index in _PART.findall(path):
        if index:
            parts.append("*" if index == "*" else int(index))
        else:
            parts.append(int(name) if name.isdigit() else name)
    return parts


def _expand(doc, parts) -> list[list]:
    """Paths with ``[*]`` expanded over the lists they index."""
    if "*" not in parts:
        return [parts]
    k = parts.index("*")
    try:
        node = _get(doc, parts[:k])
    except (KeyError, IndexError, TypeError):
        node = None
    if not isinstance(node, list):
        raise ScenarioError(f"--set {_text(parts)}: {_text(parts[:k])} is not a list")
    return [q for i in range(len(node)) for q in _expand(doc, [*parts[:k], i, *parts[k + 1:]])]


def _section_default(parts):
    """``["simulate"]`` or ``["planning", "simulate"]`` -> ``["planning", "simulate"]``: a key of
    a section absent from the file."""
    from oceanreach.scenarios import schema as S

    sections = {"planning": S.Planning, "outputs": S.Outputs, "domain": S.Domain}
    if len(parts) == 2 and parts[0] in sections and parts[1] in sections[parts[0]].model_fields:
        return list(parts)
    if len(parts) != 1:
        return None
    hits = [name for name, model in sections.items() if parts[0] in model.model_fields]
    return [hits[0], parts[0]] if len(hits) == 1 else None


def _leaves(node, prefix=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, (*prefix, i))
    if prefix:
        yield prefix


def _text(parts) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def _get(doc, parts):
    node = doc
    for p in parts:
        node = node[p]  # KeyError, IndexError or TypeError when absent
    return node


def _exists(doc, parts) -> bool:
    try:
        _get(doc, parts)
    except (KeyError, IndexError, TypeError):
        return False
    return True


def apply_overrides(doc, overrides) -> dict:
    """``doc`` with ``key.path=value`` items applied (values parsed as YAML: ``0.3``,
    ``[401, 201]``, ``true``, ``25 cm/s``). A key that is not a full path may name a unique
    leaf by its last parts (``speed`` for ``vehicles[0].speed`` when there is one vehicle)."""
    doc = copy.deepcopy(doc)
    for item in overrides:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ScenarioError(f"--set {item!r}: write key.path=value, e.g. --set vehicles[0].speed=0.3")
        try:
            value = read_yaml(raw, f"--set {key}") if raw.strip() else ""
        except NotYaml:
            value = raw
        parts = _split(key)
        if not parts:
            raise ScenarioError(f"--set {item!r}: no key")
        for path in _expand(doc, parts):
            _set(doc, path, value, key)
    return doc


def _set(doc, parts, value, key) -> None:
    """Set one path (see :func:`apply_overrides`)."""
    if not _exists(doc, parts):
        matches = [q for q in _leaves(doc) if tuple(q[-len(parts):]) == tuple(parts)]
        if len(matches) == 1:
            parts = list(matches[0])
        elif len(matches) > 1:
            raise ScenarioError(f"--set {key}: ambiguous; it matches "
                                f"{', '.join(_text(m) for m in matches[:6])}; give the full path")
        elif _section_default(parts) is not None:
            parts = _section_default(parts)
            doc.setdefault(parts[0], {})
        elif not (len(parts) > 1 and _exists(doc, parts[:-1])
                  and isinstance(_get(doc, parts[:-1]), dict)):
            raise ScenarioError(f"--set {key}: no such key in the scenario; its keys: "
                                f"{', '.join(sorted({_text(q) for q in _leaves(doc) if len(q) == 1}))} "
                                "(paths like vehicles[0].speed)")
    _get(doc, parts[:-1])[parts[-1]] = value


class _Dumper(yaml.SafeDumper):
    """Short lists of numbers and strings in flow style (``[0.3, 0.3]``), the rest in blocks."""


def _represent_list(dumper, data):
    flow = len(data) <= 8 and all(isinstance(v, int | float | str | bool) or v is None for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _represent_list)
_Dumper.add_representer(tuple, _represent_list)


def dump(doc: dict) -> str:
    """``doc`` as YAML, keys in their order, points as ``[x, y]``."""
    return yaml.dump(doc, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)
