"""YAML read with limits: a scenario file is small, shallow and expands to a few values.

``yaml.safe_load`` constructs nothing dangerous, but it will expand a kilobyte of anchors and
aliases (``&a [*b, *b, ...]``) into billions of values, and recurse until Python's stack runs
out on a value nested thousands deep. :func:`read_yaml` refuses both before constructing
anything: the text is parsed into events (a loop, no recursion) to bound its size and nesting,
then composed into nodes (aliases share their node) to count the values it expands to.
"""

from __future__ import annotations

import yaml

from oceanreach.scenarios.schema import ScenarioError

__all__ = ["MAX_BYTES", "MAX_DEPTH", "MAX_VALUES", "NotYaml", "read_yaml"]

#: the largest scenario file (the registered ones are 1–5 kB; a timetable of 10,000 positions
#: is about 300 kB)
MAX_BYTES = 2_000_000
#: the deepest nesting of mappings and lists (the schema's deepest path is 6 levels)
MAX_DEPTH = 32
#: the most values (scalars, lists, mappings) the document may expand to, aliases expanded
MAX_VALUES = 200_000


class NotYaml(ScenarioError):
    """The text is not YAML at all (a syntax error)."""


def read_yaml(source: str, label: str):
    """The YAML document in ``source``, or :class:`ScenarioError` naming ``label``: for text
    that is not YAML, longer than :data:`MAX_BYTES`, nested deeper than :data:`MAX_DEPTH`, or
    expanding (through aliases) to more than :data:`MAX_VALUES` values."""
    if len(source) > MAX_BYTES:
        raise ScenarioError(f"{label}: {len(source) / 1e6:.1f} MB of text; a scenario file is at "
                            f"most {MAX_BYTES / 1e6:g} MB")
    try:
        _check_depth(source, label)
        loader = yaml.SafeLoader(source)
        try:
            node = loader.get_single_node()
            if node is not None:
                _check_size(node, label)
            return None if node is None else loader.construct_document(node)
        finally:
            loader.dispose()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise NotYaml(f"{label}: not valid YAML{where}: {problem}") from None


def _check_depth(source: str, label: str) -> None:
    depth = 0
    for event in yaml.parse(source, Loader=yaml.SafeLoader):
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                line = event.start_mark.line + 1 if event.start_mark else "?"
                raise ScenarioError(f"{label}: values nested more than {MAX_DEPTH} deep (at line "
                                    f"{line}); a scenario is a few levels of sections and lists")
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


def _check_size(root, label: str) -> None:
    sizes: dict[int, int] = {}

    def size(node) -> int:  # values under node, aliases expanded (recursion ≤ MAX_DEPTH)
        key = id(node)
        if sizes.get(key) == 0:
            raise ScenarioError(f"{label}: an alias inside its own anchor (line "
                                f"{node.start_mark.line + 1}) makes a value that holds itself")
        if key not in sizes:
            sizes[key] = 0  # under way
            if isinstance(node, yaml.SequenceNode):
                sizes[key] = 1 + sum(size(n) for n in node.value)
            elif isinstance(node, yaml.MappingNode):
                sizes[key] = 1 + sum(size(k) + size(v) for k, v in node.value)
            else:
                sizes[key] = 1
        return sizes[key]

    n = size(root)
    if n > MAX_VALUES:
        raise ScenarioError(f"{label}: the anchors and aliases (&name, *name) expand to {n:.3g} "
                            f"values; a scenario file expands to at most {MAX_VALUES:,}")
