"""The command line's commands, one row each: its name, the line `--help` shows for it, and
the module under cli/commands/ with the two functions that build its parser and run it.

`cli/main.py` builds the parser and runs a command from this table alone, and imports a
command's module only for a run of that command (a parser of every command, with all
their options, only the tests build). `--help` and a mistyped command need no module at
all: the table holds the lines they print. So a render loads render's options and the
stages it calls, `rules list` almost nothing. A new command is one row here and one module
under cli/commands/ with

    ADD(parser: argparse.ArgumentParser) -> None    the command's arguments, on its parser
    RUN(args: argparse.Namespace) -> int            what it does; it returns the exit status

(an `AfterimageError` it raises is ended by main.py: one line, status 2).
"""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import cast

COMMANDS_PACKAGE = "afterimage_video.cli.commands"

Builder = Callable[[argparse.ArgumentParser], None]
Runner = Callable[[argparse.Namespace], int]


@dataclass(frozen=True)
class Command:
    """One command: `name`, its line in the help, and the functions `add` and `run` of the
    module cli/commands/`module`.py, looked up only when the command is built or run."""

    name: str
    help: str
    module: str
    add: str
    run: str

    def loaded(self) -> ModuleType:
        return importlib.import_module(f"{COMMANDS_PACKAGE}.{self.module}")

    def builder(self) -> Builder:
        return cast(Builder, getattr(self.loaded(), self.add))

    def runner(self) -> Runner:
        return cast(Runner, getattr(self.loaded(), self.run))


# In the order the help lists them.
COMMANDS = (
    Command("render", "make the bias and trigger images", "render", "add_render", "run_render"),
    Command("rules", "the rule sets and their properties", "rules", "add_rules", "run_rules"),
    Command(
        "presets",
        "the paper's sequences, and exporting them",
        "presets",
        "add_presets",
        "run_presets",
    ),
    Command(
        "playlist",
        "several sequences, with plays, rests and cards, in one file",
        "playlist",
        "add_playlist",
        "run_playlist",
    ),
    Command(
        "chart",
        "a test chart: greys, rule-set greys, 1-px lines",
        "chart",
        "add_chart",
        "run_chart",
    ),
    Command(
        "audit",
        "is each target seen only in the afterimage? (takes what render takes)",
        "perception",
        "add_audit",
        "run_audit",
    ),
    Command(
        "model",
        "the afterimage model fitted to the rule sets",
        "perception",
        "add_model",
        "run_model",
    ),
    Command(
        "displays",
        "display profiles (render --display)",
        "displays",
        "add_displays",
        "run_displays",
    ),
    Command(
        "calibrate",
        "one page that tunes a rule set's greys for a display",
        "calibrate",
        "add_calibrate",
        "run_calibrate",
    ),
    Command(
        "studio",
        "a local web app: every setting live, the images beside them; play and export",
        "studio",
        "add_studio",
        "run_studio",
    ),
    Command(
        "player",
        "one self-contained HTML page that shows a sequence at 1:1 device pixels",
        "pages",
        "add_player",
        "run_page_command",
    ),
    Command(
        "experiment",
        "the paper's experiment (or one's own design) as one HTML page; analyse its results",
        "pages",
        "add_experiment",
        "run_page_command",
    ),
    Command(
        "xr",
        "one self-contained WebXR page: the sequence head-locked in a headset, the player in"
        " a plain browser",
        "xr",
        "add_xr",
        "run_xr",
    ),
    Command(
        "jspsych",
        "a jsPsych study folder: one afterimage trial a sequence (takes what render takes)",
        "jspsych",
        "add_jspsych",
        "run_jspsych",
    ),
)

BY_NAME = {command.name: command for command in COMMANDS}
