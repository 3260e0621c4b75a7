"""Plugin discovery, faked with monkeypatched entry points (no package is installed)."""

from importlib import metadata

import pytest

from lancar_bench.registry import PluginError, find_plugins, load_plugin, load_translator, resolve
from tests.conftest import fake_entry_point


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


def list_json():
    import json

    from typer.testing import CliRunner

    from lancar_bench.cli import app

    result = CliRunner().invoke(app, ["list", "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_list_json_has_every_group_with_name_distribution_version_description():
    document = list_json()
    assert set(document) == {"backbones", "encoders", "translators", "scenarios", "errors"}
    ars = next(p for p in document["backbones"] if p["name"] == "ars")
    assert ars["distribution"] == "lancar-bench"
    assert ars["version"] == metadata.version("lancar-bench")
    assert ars["description"].startswith("Augmented Random Search")
    for kind in ("backbones", "encoders", "translators", "scenarios"):
        for plugin in document[kind]:
            assert set(plugin) == {"name", "distribution", "version", "description"}
            assert plugin["description"], f"{kind} {plugin['name']} has no description"
    assert {"lancar-paper"} <= {p["name"] for p in document["scenarios"]}


def test_list_puts_broken_and_duplicated_plugins_under_errors_and_lists_the_rest(fake_plugins):
    fake_plugins.append(
        fake_entry_point("broken", "no_such_module_xyz:Thing", "lancar_bench.encoders", "lancar-broken")
    )
    fake_plugins.append(fake_entry_point("ars", "other.module:ARS", "lancar_bench.backbones", "lancar-other"))
    document = list_json()
    errors = {(e["kind"], e["name"]): e for e in document["errors"]}
    assert set(errors) == {("encoders", "broken"), ("backbones", "ars")}
    assert "ModuleNotFoundError" in errors["encoders", "broken"]["message"]
    assert errors["encoders", "broken"]["distribution"] == "lancar-broken"
    assert "lancar-bench" in errors["backbones", "ars"]["message"]
    assert "lancar-other" in errors["backbones", "ars"]["message"]
    assert "broken" not in {p["name"] for p in document["encoders"]}
    assert "ars" not in {p["name"] for p in document["backbones"]}
    assert "sac" in {p["name"] for p in document["backbones"]}


def test_list_table_names_a_broken_plugin_on_stderr(fake_plugins):
    from typer.testing import CliRunner

    from lancar_bench.cli import app

    fake_plugins.append(
        fake_entry_point("broken", "no_such_module_xyz:Thing", "lancar_bench.translators", "lancar-broken")
    )
    result = CliRunner().invoke(app, ["list"])
    assert result.exit_code == 0
    assert "lexicon" in result.stdout
    assert "broken translator 'broken' (lancar-broken)" in " ".join(result.stderr.split())
