"""Per-property accuracy of the offline translators.

Usage::

    python benchmarks/translator_accuracy.py [--translators lexicon,oracle] [--misses] [--rounds 5]

Scores, per property: **exact** (the level is right) and **within one** (at most one level
off), over the properties a sentence informs; and **abstention** (unknown, as it should be) over
the properties a low-level sentence leaves unspoken. Sets:

- the ten paper cases of ``lancar-paper`` against the pack's ground truth;
- ``benchmarks/data/translation_set.toml``: 30 low-level paraphrases and 30 scenes with labels;
- ``benchmarks/data/heldout_set.toml``: 10 + 10 more, written later and never tuned on;
- ``benchmarks/data/robustness_set.toml``: 49 sentences of how people really write (negation,
  degree words, ellipsis, typos, key-value notes, idioms, sentences not about the ground), written
  before the lexicon's grammar for them and measured once; "unrelated" sentences must leave every
  property unknown. A second table scores it per phenomenon.

Prints Markdown tables (the ones in ``docs/translators.md``) and each translator's time per
sentence (the median of ``--rounds`` passes over every sentence).
"""

from __future__ import annotations

import argparse
import statistics
import time
import tomllib
from collections import defaultdict
from pathlib import Path

from lancar_bench.context import LEVELS
from lancar_bench.errors import LancarError
from lancar_bench.registry import load_scenario, load_translator
from lancar_bench.terrain import PROPERTY_NAMES

DATA = Path(__file__).with_name("data")
SETS = {
    "new": DATA / "translation_set.toml",
    "held-out": DATA / "heldout_set.toml",
    "robustness": DATA / "robustness_set.toml",
}
PLURAL = {"paraphrase": "paraphrases", "scene": "scenes", "unrelated": "unrelated"}
SHORT = {
    "restitution": "rest.",
    "lateral_friction": "friction",
    "rolling_friction": "rolling",
    "stiffness": "stiff.",
    "damping": "damping",
}


def labelled_sets(by_phenomenon: bool = False) -> dict[str, list[tuple[str, dict[str, str | None], bool]]]:
    """``set name -> [(text, expected levels, unlisted properties must be unknown)]``.

    ``by_phenomenon``: only the sentences labelled with a phenomenon, one set per phenomenon.
    """
    pack = load_scenario("lancar-paper")
    sets: dict[str, list] = defaultdict(list)
    for case in pack.cases if not by_phenomenon else ():
        name = "paper low-level (A-E)" if case.context_level == "low" else "paper high-level (F-J)"
        sets[name].append((case.description, case.expected_levels, True))
    for label, path in SETS.items():
        for item in tomllib.loads(path.read_text())["sentences"]:
            expected = {name: item.get("expected", {}).get(name) for name in PROPERTY_NAMES}
            strict = item["kind"] in ("paraphrase", "unrelated")
            if by_phenomenon:
                if "phenomenon" in item:
                    sets[item["phenomenon"]].append((item["text"], expected, strict))
                continue
            sets[f"{label} {PLURAL[item['kind']]}"].append((item["text"], expected, strict))
    return dict(sets)


def seconds_per_sentence(translator, sets, rounds: int) -> float:
    """The median over ``rounds`` of one pass over every sentence, per sentence."""
    texts = [text for items in sets.values() for text, _, _ in items]
    for text in texts:  # warm caches (the typo corrections, the knowledge base)
        translator.translate(text)
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        for text in texts:
            translator.translate(text)
        times.append((time.perf_counter() - start) / len(texts))
    return statistics.median(times)


def score(translator, items):
    """Counts per property: exact, within one, labelled; abstained, silent."""
    counts = {p: defaultdict(int) for p in PROPERTY_NAMES}
    misses = []
    for text, expected, strict in items:
        try:
            got = translator.translate(text).levels
        except LancarError:
            return None, []
        for prop in PROPERTY_NAMES:
            want, have = expected[prop], got[prop]
            c = counts[prop]
            if want is not None:
                c["labelled"] += 1
                if have == want:
                    c["exact"] += 1
                if have is not None and abs(LEVELS.index(have) - LEVELS.index(want)) <= 1:
                    c["within"] += 1
                if have != want:
                    misses.append((text, prop, want, have))
            elif strict:
                c["silent"] += 1
                c["abstained"] += have is None
                if have is not None:
                    misses.append((text, prop, None, have))
    return counts, misses


def percent(numerator: int, denominator: int) -> str:
    return "-" if denominator == 0 else f"{100 * numerator / denominator:.0f}%"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--translators", default="lexicon,oracle")
    parser.add_argument("--misses", action="store_true", help="list every wrong answer")
    parser.add_argument("--rounds", type=int, default=5, help="timing passes over every sentence")
    args = parser.parse_args()
    for name in args.translators.split(","):
        translator = load_translator(name)
        print_tables(name, translator, labelled_sets(), args.misses)
        print(f"\nrobustness set by phenomenon (`{name}`):\n")
        print_tables(name, translator, labelled_sets(by_phenomenon=True), args.misses, heading=False)
        try:
            per_sentence = seconds_per_sentence(translator, labelled_sets(), args.rounds)
        except LancarError:
            continue
        print(f"\n`{name}`: {1e3 * per_sentence:.3f} ms per sentence (median of {args.rounds} passes)")


def print_tables(name: str, translator, sets, misses_wanted: bool, heading: bool = True) -> None:
    """One Markdown table: a row per set."""
    if heading:
        print(f"\n### `{name}`\n")
    header = (
        "| set | n | "
        + " | ".join(SHORT[p] for p in PROPERTY_NAMES)
        + " | all exact | all within 1 | abstains |"
    )
    print(header)
    print("|" + "---|" * (header.count("|") - 1))
    for set_name, items in sets.items():
        counts, misses = score(translator, items)
        if counts is None:
            print(
                f"| {set_name} | {len(items)} | "
                + " | ".join("n/a" for _ in PROPERTY_NAMES)
                + " | n/a | n/a | n/a |"
            )
            continue
        cells = [
            f"{percent(c['exact'], c['labelled'])} / {percent(c['within'], c['labelled'])}"
            for c in (counts[p] for p in PROPERTY_NAMES)
        ]
        total = {
            k: sum(counts[p][k] for p in PROPERTY_NAMES)
            for k in ("exact", "within", "labelled", "abstained", "silent")
        }
        print(
            f"| {set_name} | {len(items)} | "
            + " | ".join(cells)
            + f" | {percent(total['exact'], total['labelled'])} ({total['exact']}/{total['labelled']})"
            + f" | {percent(total['within'], total['labelled'])}"
            + f" | {percent(total['abstained'], total['silent'])} |"
        )
        if misses_wanted:
            for text, prop, want, have in misses:
                print(f"    miss: {text!r} {prop}: want {want}, got {have}")


if __name__ == "__main__":
    main()
