"""The scenario registry: a scenario is a name, documented parameters and a run function."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from oceanreach.errors import InvalidInput

__all__ = ["SCENARIOS", "Scenario", "get", "register"]


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A named experiment. ``parameters`` maps each overridable name to its default;
    ``run(out, params, progress)`` writes the outputs to the folder ``out`` and returns the
    summary dictionary."""

    name: str
    description: str
    parameters: dict
    runner: Callable
    units: dict = field(default_factory=dict)

    def resolve(self, overrides: dict) -> dict:
        """Defaults updated by ``overrides``; unknown names and wrong types are errors."""
        params = dict(self.parameters)
        for key, value in overrides.items():
            if key not in params:
                raise InvalidInput(
                    f"--set {key}: unknown parameter of scenario {self.name!r}; valid: "
                    f"{', '.join(sorted(params))}"
                )
            default = params[key]
            params[key] = _coerce(key, value, default)
        return params

    def run(self, out, overrides: dict | None = None, *, quiet: bool = True) -> dict:
        return self.runner(out, self.resolve(overrides or {}), quiet=quiet)


def _coerce(key: str, value, default):
    if isinstance(default, bool):
        if isinstance(value, bool):
            return value
        raise InvalidInput(f"--set {key}={value!r}: need true or false")
    if isinstance(default, int | float) and not isinstance(default, bool):
        if isinstance(value, int | float) and not isinstance(value, bool):
            return type(default)(value) if isinstance(default, float) else _int(key, value)
        raise InvalidInput(f"--set {key}={value!r}: need a number (default {default!r})")
    if isinstance(default, tuple | list):
        if isinstance(value, tuple | list) and len(value) == len(default) and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value
        ):
            return tuple(float(v) for v in value)
        raise InvalidInput(
            f"--set {key}={value!r}: need {len(default)} numbers like {list(default)!r}"
        )
    if isinstance(default, str):
        return str(value)
    return value


def _int(key, value):
    if float(value) != int(value):
        raise InvalidInput(f"--set {key}={value!r}: need a whole number")
    return int(value)


SCENARIOS: dict[str, Scenario] = {}


def register(scenario: Scenario) -> Scenario:
    SCENARIOS[scenario.name] = scenario
    return scenario


def get(name: str) -> Scenario:
    try:
        return SCENARIOS[name]
    except KeyError:
        raise InvalidInput(
            f"scenario {name!r} is not registered; registered: {', '.join(sorted(SCENARIOS))}"
        ) from None
