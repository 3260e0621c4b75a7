"""What every command shares: the Typer app, the consoles, error reporting and ``key=value`` parsing."""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.markup import escape

from lancar_bench import __version__
from lancar_bench.errors import LancarError

app = typer.Typer(
    name="lancar-bench",
    help="Language-guided, context-aware legged locomotion benchmark (LANCAR).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
errors = Console(stderr=True)
USAGE_ERROR = 2  # as click does for a bad name or value the user typed

F = TypeVar("F", bound=Callable[..., Any])


def reports_errors(command: F) -> F:
    """Turn a :class:`LancarError` into one red line on stderr and exit code 2."""

    @wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except LancarError as error:
            errors.print(f"[red]error:[/red] {escape(str(error))}", highlight=False, soft_wrap=True)
            raise typer.Exit(USAGE_ERROR) from None

    return wrapper  # type: ignore[return-value]


def version_callback(value: bool) -> None:
    """Print the version and exit."""
    if value:
        console.print(f"lancar-bench {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=version_callback, is_eager=True, help="Show the version.")
    ] = False,
) -> None:
    """Language-guided, context-aware legged locomotion benchmark (LANCAR)."""


def parse_assignments(items: list[str] | None, what: str) -> dict[str, str]:
    """``["a=1", "b=2"]`` -> ``{"a": "1", "b": "2"}``; a malformed item names itself."""
    parsed: dict[str, str] = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise LancarError(f"{what} {item!r} is not of the form key=value")
        parsed[key.strip()] = value.strip()
    return parsed


def parse_hyperparameters(items: list[str] | None) -> dict[str, Any]:
    """``["n_top=4", "net_arch=[32, 32]"]`` -> values parsed as TOML literals."""
    import tomllib

    parsed: dict[str, Any] = {}
    for key, raw in parse_assignments(items, "hyper-parameter").items():
        try:
            parsed[key] = tomllib.loads(f"value = {raw}")["value"]
        except tomllib.TOMLDecodeError:
            parsed[key] = raw  # a bare word is a string
    return parsed
