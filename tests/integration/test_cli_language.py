"""End-to-end: ``lancar-bench translate``, ``describe`` and ``scenarios`` as a user runs them."""

import json
import tomllib
from importlib import resources


def test_translate_json_has_exactly_the_contract_keys(cli):
    result = cli("translate", "very low friction and very high damping", "--json")
    assert result.returncode == 0, result.stderr
    (line,) = result.stdout.strip().splitlines()
    record = json.loads(line)
    assert {"text", "translator", "levels", "embedding", "rationale"} <= set(record)
    assert record["translator"] == "lexicon"
    assert record["levels"] == {
        "restitution": None,
        "lateral_friction": "very low",
        "rolling_friction": None,
        "stiffness": None,
        "damping": "very high",
    }
    assert len(record["embedding"]) == 25 and sum(record["embedding"]) == 2.0
    assert record["embedding"][5] == 1.0 and record["embedding"][24] == 1.0


def test_translate_reads_one_sentence_per_line_from_stdin_and_answers_one_line_each(cli):
    sentences = (
        "an icy road\nHello, how are you?\n\nThe spot is walking on the beach near the sea under the sun.\n"
    )
    result = cli("translate", "-", "--json", stdin=sentences)
    assert result.returncode == 0, result.stderr
    records = [json.loads(line) for line in result.stdout.strip().splitlines()]
    assert [r["text"] for r in records] == [
        "an icy road",
        "Hello, how are you?",
        "The spot is walking on the beach near the sea under the sun.",
    ]
    assert records[0]["levels"]["lateral_friction"] == "very low"
    assert all(v is None for v in records[1]["levels"].values()) and records[1]["notice"]
    assert records[2]["levels"]["stiffness"] == "very low"


def test_translate_table_output_shows_levels_and_why(cli):
    result = cli("translate", "a frozen lake")
    assert result.returncode == 0
    assert (
        "lateral_friction" in result.stdout and "very low" in result.stdout and "frozen lake" in result.stdout
    )


def test_translate_nothing_about_the_ground_prints_a_notice(cli):
    result = cli("translate", "Hello, how are you?")
    assert result.returncode == 0 and "notice" in result.stdout and "unknown" in result.stdout


def test_translate_bad_input_is_one_line_exit_2(cli):
    for args, expected in [
        (
            ("translate", "ice", "--translator", "gpt"),
            "unknown translator 'gpt'; valid translators are lexicon",
        ),
        (("translate", "ice", "--model", "x"), "apply to the llm translator"),
        (("translate", "-"), "no sentence to translate"),
    ]:
        result = cli(*args, stdin="")
        assert result.returncode == 2, (args, result)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], (args, result.stderr)


def test_oracle_translator_knows_the_packs_sentences(cli):
    text = "The spot is walking on the beach near the sea under the sun."
    record = json.loads(cli("translate", text, "-t", "oracle", "--json").stdout)
    assert record["levels"]["rolling_friction"] == "very high"
    result = cli("translate", "a sentence from no pack", "-t", "oracle")
    assert result.returncode == 2 and "only knows the sentences" in result.stderr


def test_describe_given_levels_sampled_terrains_and_pack_toml(cli):
    result = cli("describe", "--level", "lateral_friction=very low", "--level", "damping=very high")
    assert result.returncode == 0 and "very low" in result.stdout and "very high damping" in result.stdout
    result = cli("describe", "--terrain", "lateral_friction=0.05")
    assert result.returncode == 0 and "very low" in result.stdout
    sampled = cli("describe", "--sample", "3", "--seed", "5")
    assert sampled.returncode == 0 and len(sampled.stdout.strip().splitlines()) >= 3
    toml = cli("describe", "--sample", "8", "--seed", "2024", "--toml")
    assert toml.returncode == 0 and toml.stdout.count("[[training.terrains]]") == 8
    assert cli("describe", "--level", "damping=wet").returncode == 2


def test_describe_toml_regenerates_the_paper_packs_training_section_exactly(cli):
    """Printed without a terminal (80 columns), the section must still be valid TOML, unwrapped."""
    result = cli("describe", "--sample", "8", "--seed", "2024", "--toml", "--spoken", "3,4,5")
    assert result.returncode == 0, result.stderr
    shipped = tomllib.loads((resources.files("lancar_bench.packs") / "lancar-paper.toml").read_text())
    assert tomllib.loads(result.stdout)["training"] == shipped["training"]
    bad = cli("describe", "--sample", "8", "--toml", "--spoken", "3,9")
    assert (
        bad.returncode == 2 and "--spoken" in bad.stderr and "from 1 to 5" in bad.stderr and bad.stdout == ""
    )


def test_scenarios_lists_and_shows_the_paper_pack(cli):
    listing = cli("scenarios")
    assert listing.returncode == 0 and "lancar-paper" in listing.stdout
    shown = cli("scenarios", "show", "lancar-paper")
    assert shown.returncode == 0
    for case in "ABCDEFGHIJ":
        assert f"{case} (" in shown.stdout
    missing = cli("scenarios", "show", "lancar-papr")
    assert missing.returncode == 2 and 'Did you mean "lancar-paper"' in missing.stderr


def test_translate_explain_names_the_words_of_each_level_and_what_was_corrected_or_set_aside(cli):
    sentence = "The robot's legs are stiff, but the floor is not slipery at all."
    result = cli("translate", "--explain", sentence)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == f"sentence: {sentence}"
    friction = next(line for line in lines if line.strip().startswith("lateral_friction"))
    assert "high" in friction and "'not slippery'" in friction
    assert any(line.strip().startswith("restitution") and "unknown" in line for line in lines)
    assert "note: 'slipery' read as 'slippery' (a typo?)" in result.stdout
    assert "about the legs, not the ground; set aside" in result.stdout
    record = json.loads(cli("translate", "--json", sentence).stdout)
    assert record["notes"] and record["levels"]["stiffness"] is None
