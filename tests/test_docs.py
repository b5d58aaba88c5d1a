"""The README is a front page and docs/ one page a topic: every relative link and picture in
them leads somewhere, every command the program has is in the front page's table."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path
from types import ModuleType
from urllib.parse import unquote

import pytest

from afterimage_video.cli.table import COMMANDS

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MAX_README_LINES = 300
# Where the Markdown says "go there": inline links and pictures, reference definitions, and
# the HTML GitHub renders (<img src>, <a href>).
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+\".*\")?\s*$", re.MULTILINE)
HTML = re.compile(r"<(?:img|a|source)\b[^>]*?\b(?:src|href|srcset)\s*=\s*[\"']([^\"']+)[\"']", re.I)
HEADING = re.compile(r"^#{1,6}[ \t]+(.+?)[ \t]*#*[ \t]*$", re.MULTILINE)
FENCE = re.compile(r"^[ \t]{0,3}(```|~~~).*?^[ \t]{0,3}\1[ \t]*$", re.MULTILINE | re.DOTALL)
# A code span ends where its paragraph does.
CODE_SPAN = re.compile(r"(`+)(?!`)(?:(?!\n[ \t]*\n).)+?(?<!`)\1(?!`)", re.DOTALL)
PICTURE = re.compile(r"\.(?:png|jpe?g|gif|svg|webp)$", re.I)
EXTERNAL = re.compile(r"^(?:[a-z][a-z0-9+.-]*:|//)", re.I)


def pages() -> list[Path]:
    """The front page, then the docs pages (the index among them)."""
    return [README, *sorted((ROOT / "docs").glob("*.md"))]


def checked_pages() -> list[Path]:
    """Every page whose links are checked: the working notes that link into docs/ too."""
    return [*pages(), ROOT / "CONTRIBUTING.md", ROOT / "CHANGELOG.md"]


def without_code(text: str) -> str:
    """The text with fenced blocks and code spans blanked out: a `[x](y)` in code is no link."""
    text = FENCE.sub(lambda found: "\n" * found.group().count("\n"), text)
    return CODE_SPAN.sub("", text)


def anchor(heading: str) -> str:
    """GitHub's anchor of a heading: the text as rendered (no code marks, link targets or
    emphasis), lower case, punctuation dropped, each space a hyphen."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = re.sub(r"<[^>]+>", "", text).replace("`", "")
    text = re.sub(r"(\*\*|__|\*|_)(.+?)\1", r"\2", text)
    text = re.sub(r"[^\w\- ]", "", text.strip().lower())
    return text.replace(" ", "-")


def anchors(page: Path) -> set[str]:
    """Every heading's anchor in `page`; a repeated heading gets -1, -2, ... as on GitHub."""
    found: set[str] = set()
    seen: dict[str, int] = {}
    for heading in HEADING.findall(FENCE.sub("", page.read_text(encoding="utf-8"))):
        base = anchor(heading)
        count = seen.get(base, 0)
        seen[base] = count + 1
        found.add(base if count == 0 else f"{base}-{count}")
    return found


def targets(page: Path) -> list[str]:
    text = without_code(page.read_text(encoding="utf-8"))
    found = LINK.findall(text) + REFERENCE.findall(text) + HTML.findall(text)
    return [target for target in found if not EXTERNAL.match(target)]


def broken_links(page: Path, root: Path = ROOT) -> list[str]:
    """Each relative link or picture of `page` that leads nowhere: no such file, a path out of
    the repository, or a #anchor that no heading of the target page has."""
    broken = []
    for target in targets(page):
        path_part, _, fragment = target.partition("#")
        destination = (page.parent / unquote(path_part)).resolve() if path_part else page
        if not destination.is_relative_to(root.resolve()):
            broken.append(f"{target}: outside the repository")
        elif not destination.exists():
            broken.append(f"{target}: no such file")
        elif fragment and destination.suffix == ".md" and fragment not in anchors(destination):
            broken.append(f"{target}: no heading #{fragment} in {destination.name}")
        elif fragment and destination.suffix != ".md":
            broken.append(f"{target}: an anchor into a file that is not Markdown")
    return broken


def page_name(page: Path) -> str:
    return page.relative_to(ROOT).as_posix()


def gallery_tool() -> ModuleType:
    """tools/gallery.py, the script that draws every picture (`make gallery`)."""
    spec = importlib.util.spec_from_file_location("gallery", ROOT / "tools" / "gallery.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("page", checked_pages(), ids=page_name)
def test_every_relative_link_and_picture_resolves(page: Path) -> None:
    assert broken_links(page) == []


def test_the_check_finds_a_missing_file_a_missing_anchor_and_a_path_outside(
    tmp_path: Path,
) -> None:
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "there.md").write_text("# There\n\n## Frame rates: NTSC, film\n")
    page = tmp_path / "docs" / "here.md"
    page.write_text(
        "# Here\n\n## A `code` heading\n\n"
        "[ok](there.md#frame-rates-ntsc-film) [ok](#a-code-heading) [ok](there.md)\n"
        '[gone](missing.md) ![gone](gallery/none.png) <img src="none.png" width="9">\n'
        "[no anchor](there.md#frame-rates) [no anchor](#here-and-there)\n"
        "[out](../../outside.md) [web](https://example.org/x.md)\n"
        "`[in code](nowhere.md)`\n\n```sh\n[in a block](nowhere.md)\n```\n"
    )
    assert broken_links(page, root=tmp_path) == [
        "missing.md: no such file",
        "gallery/none.png: no such file",
        "there.md#frame-rates: no heading #frame-rates in there.md",
        "#here-and-there: no heading #here-and-there in here.md",
        "../../outside.md: outside the repository",
        "none.png: no such file",
    ]


def test_headings_get_githubs_anchors() -> None:
    assert anchor("What the viewer will see: the afterimage model") == (
        "what-the-viewer-will-see-the-afterimage-model"
    )
    assert anchor("Shapes: words, SVG drawings, bitmaps, ASCII grids, patterns") == (
        "shapes-words-svg-drawings-bitmaps-ascii-grids-patterns"
    )
    assert anchor("One calibration, every rule set") == "one-calibration-every-rule-set"
    assert anchor("`render --text` and [Words](x.md)") == "render---text-and-words"


def test_the_readme_is_a_front_page() -> None:
    lines = README.read_text(encoding="utf-8").count("\n")
    assert lines <= MAX_README_LINES, f"README.md has {lines} lines"


def test_every_docs_page_is_in_the_index() -> None:
    index = ROOT / "docs" / "README.md"
    linked = {(index.parent / target.partition("#")[0]).resolve() for target in targets(index)}
    unlisted = [page.name for page in pages()[1:] if page != index and page not in linked]
    assert unlisted == []


def command_rows() -> list[str]:
    """The rows of the README's table of commands, each starting with the command's code."""
    text = README.read_text(encoding="utf-8")
    assert "\n## Commands\n" in text, "README.md has no section '## Commands'"
    section = text.split("\n## Commands\n", 1)[1].split("\n## ", 1)[0]
    return [line for line in section.splitlines() if line.startswith("| `")]


def subcommands(help_text: str) -> list[str]:
    """The subcommands a --help lists: the {a,b,...} line under "positional arguments"."""
    positionals = help_text.split("positional arguments:\n", 1)
    if len(positionals) == 1:
        return []
    section = positionals[1].split("\n\n", 1)[0]
    choices = re.search(r"^\s+\{([\w,-]+)\}\s*$", section, re.MULTILINE)
    return choices.group(1).split(",") if choices else []


def test_every_command_is_in_the_readmes_table_with_its_page(run_cli) -> None:  # type: ignore[no-untyped-def]
    # The commands are the command line's table of them, which --help lists.
    commands = [command.name for command in COMMANDS]
    status, out, _ = run_cli("--help")
    assert status == 0 and subcommands(out) == commands
    names = []
    for command in commands:
        status, out, _ = run_cli(command, "--help")
        assert status == 0
        names += [f"{command} {sub}" for sub in subcommands(out)] or [command]
    rows = command_rows()
    table = [row.split("`", 2)[1] for row in rows]
    missing = [name for name in names if not any(re.match(rf"{name}( |$)", c) for c in table)]
    assert missing == []
    assert [row for row in rows if "](docs/" not in row] == []  # each row links to its page


def test_every_picture_is_one_the_tool_draws() -> None:
    # "Every picture is drawn by the tool": each picture a page shows is one that
    # tools/gallery.py draws into docs/gallery/, and that folder holds no picture it does not.
    gallery = gallery_tool()
    folder = ROOT / "docs" / "gallery"
    drawn = {
        path.resolve()
        for command in gallery.commands(folder, "640x320", [])
        for path in gallery.pictures(command)
    }
    shown = {
        (page.parent / unquote(target.partition("#")[0])).resolve()
        for page in pages()
        for target in targets(page)
        if PICTURE.search(target.partition("#")[0])
    }
    assert len(shown) > 10  # the parser finds them
    assert sorted(path.name for path in shown - drawn) == []
    assert sorted(path.name for path in set(folder.iterdir()) - drawn) == []
