"""Write the lexicon's ``[fuzzy] never`` list: real English words a typo rule would misread.

Usage (authoring time only; wordfreq is not a dependency of lancar-bench)::

    pip install wordfreq
    python scripts/lexicon_near_misses.py [--top 50000]

For each of the ``--top`` commonest English words (wordfreq) that the knowledge base does not
know, it asks the lexicon's typo rule (``KnowledgeBase.correction``, with no ``never`` list) what
the word would be read as; every word that would be read as something is real English, so it goes
in the list. The list replaces the ``never`` key of ``[fuzzy]`` in ``lexicon.toml``.
"""

from __future__ import annotations

import argparse
import re
from dataclasses import replace
from pathlib import Path

from lancar_bench.language.lexicon import load_knowledge_base

LEXICON = Path(__file__).resolve().parents[1] / "lancar_bench" / "language" / "lexicon.toml"


def near_misses(top: int) -> list[str]:
    """The common English words the typo rule would read as a knowledge-base word."""
    from wordfreq import top_n_list

    kb = replace(load_knowledge_base(), fuzzy_never=frozenset(), _corrections={})
    return sorted(word for word in top_n_list("en", top) if word.isalpha() and kb.correction(word))


def main() -> None:
    """Write the list into lexicon.toml."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--top", type=int, default=50_000)
    args = parser.parse_args()
    words = near_misses(args.top)
    lines, line = [], "never = ["
    for word in words:
        item = f'"{word}", '
        if len(line) + len(item) > 100:
            lines.append(line.rstrip())
            line = "         "
        line += item
    lines.append(line.rstrip(", ") + "]")
    text = LEXICON.read_text()
    block = "\n".join(lines) + "\n"
    text = re.sub(r"(\[fuzzy\]\n)(never = \[.*?\]\n)?", lambda m: m.group(1) + block, text, flags=re.S)
    LEXICON.write_text(text)
    print(f"{len(words)} words -> {LEXICON}")


if __name__ == "__main__":
    main()
