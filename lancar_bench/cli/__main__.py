"""``python -m lancar_bench.cli``."""

from lancar_bench.cli import app

app()
