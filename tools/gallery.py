"""Draw the pictures of the README and docs/ with the tool itself: for each rule set f1..f6
its diagram (PNG and SVG) and a contact sheet of a render, the multi-trigger sheet of
Figure 11, sheets of a word drawn with narrow letters, a symbol on a pattern, an SVG logo
and a three-tone drawing, the colour sheets; and the studio's own screenshot
(tools/studio_screenshot.py).

    python tools/gallery.py [--out docs/gallery] [--font FILE --letter-height N]

Every image comes from the command line the user has (`rules diagram`, `render --sheet`),
run in-process; a failure stops the script with that command's exit status.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from afterimage_video.cli.main import main as afterimage_video

RULE_SETS = ("f1", "f2", "f3", "f4", "f5", "f6")
SEED = 1
# One word per sheet (Section 3.1: "a single word"), and Figure 11's "hello" and "world".
WORD = "hello"
MULTI = ("hello", "world")
# The options after which a command names a file it writes.
OUTPUTS = ("-o", "--sheet")
# Not a command of the program: the studio, started as a user starts it, photographs itself.
STUDIO_SCREENSHOT = "studio-screenshot"


def run(*argv: str) -> None:
    print("afterimage-video", " ".join(argv))
    if argv[0] == STUDIO_SCREENSHOT:
        sys.path.insert(0, str(Path(__file__).parent))
        from studio_screenshot import screenshot

        screenshot(Path(argv[-1]))
        return
    try:
        status = afterimage_video(list(argv))
    except SystemExit as exit_:
        status = int(exit_.code or 0)
    if status:
        sys.exit(status)


def commands(out: Path, crop: str, text_options: Sequence[str]) -> list[list[str]]:
    """Every command the gallery runs, in order; each picture is one of their outputs."""
    seed = ("--seed", str(SEED))
    words = [option for word in MULTI for option in ("--text", word)]
    per_rule_set = [
        command
        for name in RULE_SETS
        for command in (
            ["rules", "diagram", name,
             "-o", str(out / f"{name}.png"), "-o", str(out / f"{name}.svg")],
            ["render", "--text", WORD, "--rules", name, *seed, *text_options,
             "--sheet", str(out / f"{name}-sheet.png"), "--sheet-crop", crop],
        )
    ]  # fmt: skip
    return [
        *per_rule_set,
        ["render", *words, "--rules", "f6", *seed, *text_options,
         "--sheet", str(out / "f6-hello-world-sheet.png"), "--sheet-crop", crop],
        # A word too wide for the grid in regular letters, drawn with narrow ones.
        ["render", "--text", "window", "--rules", "f6", *seed, *text_options,
         "--sheet", str(out / "window-f6-sheet.png")],
        # Shapes beyond words: Video Example II's symbol on a pattern, an SVG logo, and a
        # three-tone drawing driving f3's three levels.
        ["render", "presets/video-example-2-f1-symbol-pattern.toml",
         "--sheet", str(out / "video-example-2-sheet.png")],
        ["render", "--svg", "examples/logo.svg", "--rules", "f6", *seed,
         "--sheet", str(out / "logo-f6-sheet.png")],
        ["render", "--svg", "examples/three-tone.svg", "--rules", "f3", *seed,
         "--sheet", str(out / "three-tone-f3-sheet.png")],
        # Colour (docs/colour.md): the two colour presets, a word in cone space, and one
        # rule set a channel.
        ["render", "presets/colour-red-word-seen-in-cyan.toml",
         "--sheet", str(out / "colour-red-word-cyan-sheet.png")],
        ["render", "presets/colour-sunset-two-colour-svg.toml",
         "--sheet", str(out / "colour-sunset-sheet.png")],
        ["render", "--text", WORD, "--channels", "lms", "--text-colour", "#ffa0a0",
         "--background-colour", "white", *seed, *text_options,
         "--sheet", str(out / "colour-lms-sheet.png"), "--sheet-crop", crop],
        ["render", "--text", WORD, "--rules", "f3,f6,f6", "--text-colour", "#808000",
         "--background-colour", "#800000", *seed, *text_options,
         "--sheet", str(out / "colour-f3-f6-f6-sheet.png"), "--sheet-crop", crop],
        [STUDIO_SCREENSHOT, "-o", str(out / "studio.png")],
    ]  # fmt: skip


def pictures(command: Sequence[str]) -> list[Path]:
    """The files one of the gallery's commands writes: what follows each -o and --sheet."""
    return [Path(command[at + 1]) for at, word in enumerate(command[:-1]) if word in OUTPUTS]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("docs/gallery"))
    parser.add_argument("--font", help="a TTF/OTF instead of the grid font")
    parser.add_argument("--letter-height", help="capital height in cells")
    parser.add_argument("--crop", default="640x320", help="middle section of the sheets, WxH")
    args = parser.parse_args()
    text_options: list[str] = []
    if args.font:
        text_options += ["--font", args.font]
    if args.letter_height:
        text_options += ["--letter-height", args.letter_height]
    for command in commands(args.out, args.crop, text_options):
        run(*command)


if __name__ == "__main__":
    main()
