"""The ``lancar-bench`` command line: one module per command group, sharing :mod:`.console`.

Commands parse arguments and call library functions; importing this package registers them all.
Commands import the library inside their functions, so that ``lancar-bench --help`` and a typo in
a name answer at once, without loading pandas, torch or PyBullet.
"""

from lancar_bench.cli import agents, language, plugins, runs  # noqa: F401 - they register their commands
from lancar_bench.cli.console import app

__all__ = ["app"]
