"""The command line's one table of commands (cli/table.py): every row names a module and two
functions that exist, the parser holds exactly the table's commands, and a run builds only
the command it names."""

from __future__ import annotations

import argparse
import inspect

import pytest

from afterimage_video.cli.main import build_parser, main
from afterimage_video.cli.table import COMMANDS, Command


def subparser_choices(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert len(actions) == 1
    return dict(actions[0].choices)


def help_lines(parser: argparse.ArgumentParser) -> dict[str, str | None]:
    actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return {choice.dest: choice.help for choice in actions[0]._choices_actions}


def test_every_command_is_named_once() -> None:
    names = [command.name for command in COMMANDS]
    assert len(names) == len(set(names)) and "render" in names


@pytest.mark.parametrize("command", COMMANDS, ids=lambda command: command.name)
def test_each_row_names_a_builder_and_a_runner_of_its_module(command: Command) -> None:
    module = command.loaded()
    assert module.__name__ == f"afterimage_video.cli.commands.{command.module}"
    builder, runner = command.builder(), command.runner()
    assert inspect.isfunction(builder) and inspect.isfunction(runner)
    assert builder.__module__ == runner.__module__ == module.__name__
    assert len(inspect.signature(builder).parameters) == 1
    assert len(inspect.signature(runner).parameters) == 1
    assert inspect.signature(runner).return_annotation == "int"  # the exit status


def test_the_full_parser_holds_the_tables_commands_in_its_order() -> None:
    parser = build_parser()
    assert list(subparser_choices(parser)) == [command.name for command in COMMANDS]
    assert help_lines(parser) == {command.name: command.help for command in COMMANDS}


@pytest.mark.parametrize("command", COMMANDS, ids=lambda command: command.name)
def test_a_run_builds_the_command_it_names_alone(command: Command) -> None:
    choices = subparser_choices(build_parser(command.name))
    assert list(choices) == [command.name]
    # ... with its options: more than argparse's own -h.
    assert len(choices[command.name]._actions) > 1


def test_a_word_that_names_no_command_gets_every_name_and_no_options() -> None:
    choices = subparser_choices(build_parser("rendr"))
    assert list(choices) == [command.name for command in COMMANDS]
    assert all(len(parser._actions) == 1 for parser in choices.values())  # -h alone


def test_a_runners_status_is_the_programs(capsys: pytest.CaptureFixture[str]) -> None:
    # rules list returns 0; a rule set that is no file is the user's error: status 2.
    assert main(["rules", "list"]) == 0
    with pytest.raises(SystemExit) as stopped:
        main(["rules", "show", "no-such-rules.toml"])
    assert stopped.value.code == 2
    assert capsys.readouterr().err.startswith("afterimage-video: error: ")
