"""A small playlist for the pages' and scenes' tests: two presets of patterns, 160 x 120 px,
the first played twice with rests, the second after a card."""

from __future__ import annotations

from pathlib import Path

PRESET = """title = "{name}"
seed = {seed}
viewing = "{viewing}"
size = [160, 120]
square = 10
blur = 5
targets = [{{ pattern = "checkerboard" }}]
bias_seconds = {bias}
trigger_seconds = {trigger}
"""

SHOW = """title = "room 2"
rest_seconds = {rest}
[[items]]
preset = "one.toml"
plays = 2
[[items]]
preset = "two.toml"
card = "Look at the cross"
card_seconds = {card}
"""


def write_playlist(
    folder: Path,
    viewings: tuple[str, str] = ("98@60", "98@60"),
    seconds: tuple[str, str, str, str] = ("2", "1", "1", "0.5"),
) -> Path:
    """show.toml and its presets in `folder`; each preset made for its viewing; `seconds`:
    the bias's, the trigger's, the rests' and the card's."""
    bias, trigger, rest, card = seconds
    for name, seed, viewing in (("one", 1, viewings[0]), ("two", 2, viewings[1])):
        preset = PRESET.format(name=name, seed=seed, viewing=viewing, bias=bias, trigger=trigger)
        (folder / f"{name}.toml").write_text(preset)
    show = folder / "show.toml"
    show.write_text(SHOW.format(rest=rest, card=card))
    return show
