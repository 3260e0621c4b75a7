"""Plugin discovery, faked with monkeypatched entry points (no package is installed)."""

from importlib import metadata

import pytest

from lancar_bench import registry
from lancar_bench.registry import PluginError, find_plugins, load_plugin, load_translator, resolve


class FakeDist:
    def __init__(self, name, version="1.0"):
        self.name, self.version = name, version


def fake_entry_point(name, value, group, dist):
    entry_point = metadata.EntryPoint(name=name, value=value, group=group)
    return entry_point._for(FakeDist(dist)) if hasattr(entry_point, "_for") else entry_point


@pytest.fixture
def fake_plugins(monkeypatch):
    real = metadata.entry_points
    extra = []

    def entry_points(group=None, **kw):
        found = list(real(group=group, **kw)) if group else []
        return found + [ep for ep in extra if ep.group == group]

    monkeypatch.setattr(registry.metadata, "entry_points", entry_points)
    registry.load_scenario.cache_clear()
    yield extra
    registry.load_scenario.cache_clear()


def test_builtins_are_found_without_importing_them():
    names = {p.name: p for p in find_plugins("translators")}
    assert {"lexicon", "llm", "oracle"} <= set(names)
    assert names["lexicon"].distribution == "lancar-bench"


def test_unknown_name_lists_the_valid_ones_and_suggests_the_nearest():
    with pytest.raises(
        PluginError,
        match=r"unknown translator 'lexcon'; valid translators are .*lexicon.*Did you mean \"lexicon\"",
    ):
        resolve("translators", "lexcon")


def test_unknown_kind():
    with pytest.raises(PluginError, match="unknown plugin kind 'robots'"):
        find_plugins("robots")


def test_a_broken_plugin_is_reported_by_name_and_distribution_and_the_rest_keep_working(fake_plugins):
    fake_plugins.append(
        fake_entry_point("broken", "no_such_module_xyz:Thing", "lancar_bench.translators", "lancar-broken")
    )
    with pytest.raises(
        PluginError, match=r'failed to load translator "broken" from lancar-broken 1.0: ModuleNotFoundError'
    ):
        load_plugin("translators", "broken")
    assert load_translator("lexicon").translate("icy").levels["lateral_friction"] == "very low"


def test_two_distributions_claiming_one_name_is_an_error_naming_both(fake_plugins):
    fake_plugins.append(
        fake_entry_point("lexicon", "other.module:Lexicon", "lancar_bench.translators", "lancar-other")
    )
    with pytest.raises(
        PluginError, match=r"'lexicon' is claimed by more than one plugin: lancar-bench .* and lancar-other"
    ):
        load_plugin("translators", "lexicon")
