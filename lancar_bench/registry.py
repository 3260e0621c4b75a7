"""One place that discovers plugins from entry points, the built-ins included.

Discovery (:func:`find_plugins`) reads package metadata and imports nothing; loading
(:func:`load_plugin`) imports one plugin when it is used. A plugin that fails to import is
reported with its name, distribution and error, and the others keep working; two distributions
claiming one name in one group is an error that names both.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from functools import cache
from importlib import metadata
from typing import Any

from lancar_bench.errors import LancarError

GROUPS: dict[str, str] = {
    "backbones": "lancar_bench.backbones",
    "encoders": "lancar_bench.encoders",
    "translators": "lancar_bench.translators",
    "scenarios": "lancar_bench.scenarios",
}
KIND_SINGULAR = {
    "backbones": "backbone",
    "encoders": "encoder",
    "translators": "translator",
    "scenarios": "scenario",
}


class PluginError(LancarError):
    """A plugin is unknown, broken or claimed twice."""


@dataclass(frozen=True)
class PluginInfo:
    """A discovered (not yet imported) plugin."""

    kind: str
    name: str
    value: str  # "module:attribute"
    distribution: str
    version: str
    entry_point: metadata.EntryPoint


def _check_kind(kind: str) -> str:
    if kind not in GROUPS:
        raise PluginError(f"unknown plugin kind {kind!r}; valid kinds are {', '.join(GROUPS)}")
    return GROUPS[kind]


def find_plugins(kind: str) -> list[PluginInfo]:
    """Every entry point of one kind, sorted by name then distribution, without importing any."""
    group = _check_kind(kind)
    found = []
    for entry_point in metadata.entry_points(group=group):
        dist = entry_point.dist
        found.append(
            PluginInfo(
                kind=kind,
                name=entry_point.name,
                value=entry_point.value,
                distribution=dist.name if dist is not None else "<unknown>",
                version=dist.version if dist is not None else "",
                entry_point=entry_point,
            )
        )
    return sorted(found, key=lambda p: (p.name, p.distribution))


def plugin_names(kind: str) -> list[str]:
    """The distinct plugin names of one kind."""
    return sorted({p.name for p in find_plugins(kind)})


def resolve(kind: str, name: str) -> PluginInfo:
    """The one plugin called ``name``; unknown or duplicated names raise :class:`PluginError`."""
    plugins = [p for p in find_plugins(kind) if p.name == name]
    if not plugins:
        valid = plugin_names(kind)
        hint = difflib.get_close_matches(name, valid, n=1)
        suggestion = f' Did you mean "{hint[0]}"?' if hint else ""
        raise PluginError(
            f"unknown {KIND_SINGULAR[kind]} {name!r}; "
            f"valid {kind} are {', '.join(valid) or '(none)'}.{suggestion}"
        )
    if len(plugins) > 1:
        raise PluginError(
            f"{KIND_SINGULAR[kind]} {name!r} is claimed by more than one plugin: "
            f"{' and '.join(f'{p.distribution} ({p.value})' for p in plugins)}"
        )
    return plugins[0]


def load_plugin(kind: str, name: str) -> Any:
    """Import and return the object registered as ``name`` in ``kind``."""
    return load_entry(resolve(kind, name))


def load_entry(info: PluginInfo) -> Any:
    """Import and return a discovered plugin; a failing import names it and its distribution."""
    try:
        return info.entry_point.load()
    except Exception as error:  # a plugin's import may raise anything
        raise PluginError(
            f'failed to load {KIND_SINGULAR[info.kind]} "{info.name}" from {info.distribution} '
            f"{info.version}: {type(error).__name__}: {error}"
        ) from error


def load_translator(name: str, **options: Any) -> Any:
    """An instance of the translator plugin ``name``."""
    factory = load_plugin("translators", name)
    return factory(**options)


def load_encoder(name: str, pack: Any, **options: Any) -> Any:
    """An instance of the encoder plugin ``name`` for a scenario pack."""
    factory = load_plugin("encoders", name)
    return factory(pack, **options)


@cache
def load_scenario(name: str) -> Any:
    """The scenario pack registered as ``name`` (its entry point is a no-argument callable)."""
    factory = load_plugin("scenarios", name)
    try:
        pack = factory()
    except LancarError:
        raise
    except Exception as error:
        raise PluginError(f'scenario "{name}" failed to build: {type(error).__name__}: {error}') from error
    if pack.name != name:
        raise PluginError(f"scenario entry point {name!r} returned a pack named {pack.name!r}")
    if pack.training_from is not None:
        pack = _borrow_training(pack)
    return pack


def _borrow_training(pack: Any) -> Any:
    """``pack`` with the training terrains of the pack its ``[training] from`` names."""
    from dataclasses import replace

    if pack.training_from == pack.name:
        raise PluginError(f"scenario {pack.name!r} borrows its training terrains from itself")
    lender = load_scenario(pack.training_from)
    if lender.training_from is not None:
        raise PluginError(
            f"scenario {pack.name!r} borrows training terrains from {lender.name!r}, which borrows "
            f"them from {lender.training_from!r}; name the pack that defines them"
        )
    return replace(
        pack,
        training=lender.training,
        training_seed=lender.training_seed,
        training_spoken=lender.training_spoken,
    )


def load_all_scenarios() -> list[Any]:
    """Every installed scenario pack that loads; broken ones are skipped (``list`` reports them)."""
    packs = []
    for name in plugin_names("scenarios"):
        try:
            packs.append(load_scenario(name))
        except LancarError:
            continue
    return packs


@dataclass(frozen=True)
class PluginListing:
    """One plugin as ``lancar-bench list`` shows it."""

    name: str
    distribution: str
    version: str
    description: str


@dataclass(frozen=True)
class PluginFault:
    """A plugin that cannot be used: it fails to import, or its name is claimed twice."""

    kind: str
    name: str
    distribution: str
    message: str


def one_line_description(obj: Any) -> str:
    """A plugin's ``description`` attribute, else the first line of its docstring."""
    text = getattr(obj, "description", None)
    if not isinstance(text, str) or not text.strip():
        text = getattr(obj, "__doc__", None) or ""
    lines = [line.strip() for line in text.strip().splitlines()]
    return lines[0] if lines else ""


def inventory() -> tuple[dict[str, list[PluginListing]], list[PluginFault]]:
    """Every installed plugin by kind, imported to read its description; faults kept apart.

    A plugin that fails to import, and both claimants of a duplicated name, go to the faults; the
    others are listed.
    """
    listed: dict[str, list[PluginListing]] = {kind: [] for kind in GROUPS}
    faults: list[PluginFault] = []
    for kind in GROUPS:
        plugins = find_plugins(kind)
        for name in sorted({p.name for p in plugins}):
            claimants = [p for p in plugins if p.name == name]
            try:
                info = resolve(kind, name)
                obj = load_entry(info)
            except PluginError as error:
                distributions = " and ".join(p.distribution for p in claimants)
                faults.append(PluginFault(kind, name, distributions, str(error)))
                continue
            listed[kind].append(
                PluginListing(name, info.distribution, info.version, one_line_description(obj))
            )
    return listed, faults
