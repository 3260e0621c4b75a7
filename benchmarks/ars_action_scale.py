"""ARS before/after training for action spaces scaled by several factors of the shipped A1 spec.

Usage::

    python benchmarks/ars_action_scale.py [--factors 4,2,1] [--train-steps 192000] [--episodes 4]

For each factor it writes a copy of ``a1.toml`` with ``clearance_scale``, ``penetration_scale`` and
``residual_scale`` multiplied by it, trains ARS (embedding, quick preset) on it, and prints the
mean evaluation reward on the 8 training terrains before (the zero policy) and after training,
like ``benchmarks/ars_learns.py``. Factor 4 is the spec's earlier action scale.
"""

from __future__ import annotations

import argparse
import re
import statistics
import tempfile
from importlib import resources
from pathlib import Path

from ars_learns import before_and_after  # benchmarks/ is the script's folder, so on sys.path

from lancar_bench.training import resolve_config


def scaled_spec(factor: float, folder: Path) -> Path:
    """A copy of the A1 spec with its three action scales multiplied by ``factor``."""
    text = (resources.files("lancar_bench.envs.robots") / "a1.toml").read_text()

    def scale(match: re.Match) -> str:
        numbers = [float(x) * factor for x in re.findall(r"[\d.]+", match.group(2))]
        value = f"[{', '.join(f'{x:g}' for x in numbers)}]" if "[" in match.group(2) else f"{numbers[0]:g}"
        return f"{match.group(1)}{value}"

    text = re.sub(r"^((?:clearance|penetration|residual)_scale = )(.*)$", scale, text, flags=re.M)
    path = folder / f"a1_x{factor:g}.toml"
    path.write_text(text)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--factors", default="4,2,1")
    parser.add_argument("--train-steps", type=int, default=None)
    parser.add_argument("--episodes", type=int, default=4)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        for factor in (float(f) for f in args.factors.split(",")):
            options = {"robot": str(scaled_spec(factor, Path(scratch)))}
            config = resolve_config("ars", "embedding", train_steps=args.train_steps, env_options=options)
            before_results, after_results, _ = before_and_after(config, args.episodes)
            before = statistics.mean(r.reward for r in before_results)
            after = statistics.mean(r.reward for r in after_results)
            gain = after - before
            print(f"factor={factor:g} before={before:.1f} after={after:.1f} gain={gain:.1f}", flush=True)


if __name__ == "__main__":
    main()
