"""The command line's argparse parser class, which every command's subcommands use too, so
that an error anywhere reads the same."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any, NoReturn

from afterimage_video.cli.terminal import say
from afterimage_video.printable import printable, shortened_quotes
from afterimage_video.program import PROG, package_version


class Parser(argparse.ArgumentParser):
    """argparse, but the usage is one line pointing to the help (that of `render` fills
    16), and the error, last as in argparse, starts with the program's name, subcommand
    or not. The message quotes the arguments given, which may hold control characters: they
    are escaped, as in every other line the tool prints."""

    def error(self, message: str) -> NoReturn:
        shown = shortened_quotes(printable(message))
        self.exit(2, f"usage: {self.prog} ... (see {self.prog} --help)\n{PROG}: error: {shown}\n")


class VersionAction(argparse.Action):
    """--version, with the version looked up only when asked for (the package metadata takes
    longer to read than the rest of the parser takes to build)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, help="show the version and exit")

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: str | Sequence[Any] | None,
        option_string: str | None = None,
    ) -> None:
        say(f"{PROG} {package_version()}")  # on stdout, as argparse's own version action
        parser.exit()


def subcommands(parser: argparse.ArgumentParser, dest: str) -> Any:
    """The subparsers of a command that has subcommands (`rules list`, ...), one required."""
    return parser.add_subparsers(dest=dest, required=True, parser_class=Parser)
