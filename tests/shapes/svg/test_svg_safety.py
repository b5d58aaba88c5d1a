"""Untrusted SVG: no entity expansion, nothing fetched, bounded size; errors name the element."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest
from fontTools.misc.transform import Transform
from shapes_helpers import SMALL, write_svg

from afterimage_video.cli.main import main
from afterimage_video.errors import ShapeError
from afterimage_video.shapes.raster.raster import PenOp, Point
from afterimage_video.shapes.svg import drawing, geometry, values, xml
from afterimage_video.shapes.svg.drawing import SvgDrawing, parse_svg
from afterimage_video.shapes.target import SvgTarget, target_grid

SVG_OPEN = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 16">'

BILLION_LAUGHS = (
    '<?xml version="1.0"?>\n<!DOCTYPE svg [\n <!ENTITY a "lollollollollollollollollollol">\n'
    + "".join(f' <!ENTITY {chr(98 + k)} "{("&" + chr(97 + k) + ";") * 10}">\n' for k in range(9))
    + "]>\n"
    + SVG_OPEN
    + "<desc>&j;</desc></svg>"
)


def _parse(text: str) -> SvgDrawing:
    return parse_svg(text.encode("utf-8"), "t.svg")


def test_entity_bomb_is_refused_before_any_expansion() -> None:
    with pytest.raises(ShapeError, match=r"t.svg line 2: DOCTYPE .* internal subset .* refused"):
        _parse(BILLION_LAUGHS)


def test_external_entity_is_refused(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("white", encoding="utf-8")
    text = (
        f'<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "{secret.as_uri()}">]>'
        f'{SVG_OPEN}<rect width="2" height="2" fill="&x;"/></svg>'
    )
    with pytest.raises(ShapeError, match="internal subset"):
        _parse(text)


def test_parameter_entity_is_refused(tmp_path: Path) -> None:
    text = f'<!DOCTYPE svg [<!ENTITY % p SYSTEM "{tmp_path.as_uri()}/x.dtd"> %p;]>{SVG_OPEN}</svg>'
    with pytest.raises(ShapeError, match="internal subset"):
        _parse(text)


def test_external_dtd_is_never_read(tmp_path: Path) -> None:
    # Were evil.dtd read, its attribute default would make the rect white and &x; "white".
    dtd = tmp_path / "evil.dtd"
    dtd.write_text('<!ENTITY x "white"><!ATTLIST rect fill CDATA "white">', encoding="utf-8")
    body = '<rect width="2" height="2"/><rect x="4" width="2" height="2" fill="&x;"/>'
    text = f'<?xml version="1.0"?><!DOCTYPE svg SYSTEM "{dtd.as_uri()}">{SVG_OPEN}{body}</svg>'
    drawing = _parse(text)
    assert [paint.lightness for paint in drawing.paints] == [0.0, 0.0]


def test_the_usual_public_svg_doctype_is_accepted() -> None:
    text = (
        '<?xml version="1.0" standalone="no"?>\n<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN"'
        ' "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n'
        f'{SVG_OPEN}<rect width="2" height="2" fill="white"/></svg>'
    )
    assert [paint.lightness for paint in _parse(text).paints] == [1.0]


def test_a_linked_style_sheet_is_refused_like_a_style_element() -> None:
    text = f'<?xml version="1.0"?>\n<?xml-stylesheet href="s.css"?>\n{SVG_OPEN}<rect/></svg>'
    with pytest.raises(ShapeError, match=r"t.svg line 2: <\?xml-stylesheet\?>: CSS style sheets"):
        _parse(text)


def test_other_processing_instructions_are_ignored() -> None:
    body = '<?editor-hint x?><rect width="4" height="4" fill="white"/>'
    assert len(_parse(f"{SVG_OPEN}{body}</svg>").paints) == 1


def test_undefined_entity_is_an_error_with_its_place() -> None:
    with pytest.raises(
        ShapeError, match=r"t.svg line 2, column \d+: not well-formed XML: undefined"
    ):
        _parse(f"{SVG_OPEN}\n<desc>&nbsp;</desc></svg>")


def test_huge_file_is_refused_unread(tmp_path: Path) -> None:
    path = tmp_path / "huge.svg"
    with path.open("wb") as handle:
        handle.write(SVG_OPEN.encode())
        handle.write(b" " * drawing.MAX_BYTES)
        handle.write(b"</svg>")
    with pytest.raises(ShapeError, match=r"huge.svg: larger than 4,194,304 bytes"):
        target_grid(SvgTarget(path), SMALL, 2)


def test_too_many_elements_are_refused() -> None:
    with pytest.raises(ShapeError, match="more than 5,000 elements"):
        _parse(SVG_OPEN + "<g/>" * xml.MAX_ELEMENTS + "</svg>")


def test_too_many_transform_functions_are_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(drawing, "MAX_TRANSFORMS", 10)
    parsed: list[str] = []
    parse = values.parse_transform

    def recorded(text: str, where: str) -> Transform:
        parsed.append(text)
        return parse(text, where)

    monkeypatch.setattr(drawing, "parse_transform", recorded)
    # Ten in all, on the root, a group and a shape, are composed.
    shape = '<rect width="4" height="4" fill="white" transform="scale(1) translate(1 1)"/>'
    group = f'<g transform="{"rotate(0) " * 5}">{shape}</g>'
    root = SVG_OPEN.replace("<svg ", '<svg transform="skewX(0) skewY(0) matrix(1 0 0 1 0 0)" ')
    assert len(_parse(f"{root}{group}</svg>").paints) == 1
    # One more is refused before its list is parsed.
    parsed.clear()
    with pytest.raises(ShapeError, match=r"line 1: <rect>: more than 10 transform functions"):
        _parse(f"{root}{group.replace('scale(1)', 'scale(1) scale(1)')}</svg>")
    assert len(parsed) == 2  # the root's and the group's


def test_deep_nesting_is_refused() -> None:
    depth = xml.MAX_DEPTH + 1
    with pytest.raises(ShapeError, match="nested more than 64 deep"):
        _parse(SVG_OPEN + "<g>" * depth + "</g>" * depth + "</svg>")


def test_too_many_outline_points_are_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(drawing, "MAX_POINTS", 1000)
    path_data = "M0 0" + " l1 0 0 1" * 600
    with pytest.raises(ShapeError, match="more than 1,000 outline points"):
        _parse(f'{SVG_OPEN}<path d="{path_data}"/></svg>')
    # A stroke's outline counts too, and is cut short while it is built.
    with pytest.raises(ShapeError, match=r"<polyline>: .* more than 1,000 outline points"):
        points = " ".join(f"{k},{k % 2}" for k in range(300))
        _parse(f'{SVG_OPEN}<polyline points="{points}" stroke="white" fill="none"/></svg>')


def test_a_path_too_long_for_one_outline_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    # The one-outline limit, as the walk counts an outline and as the geometry counts numbers.
    monkeypatch.setattr(drawing, "MAX_OUTLINE_POINTS", 100)
    monkeypatch.setattr(geometry, "MAX_OUTLINE_POINTS", 100)
    # 120 points from 240 numbers: parsed, then refused as one outline.
    with pytest.raises(ShapeError, match=r"line 1: <path>: more than 100 points; simplify"):
        _parse(f'{SVG_OPEN}<path d="M0 0{" l1 0" * 119}"/></svg>')
    # 302 numbers, more than 3 x 100: refused before parsing.
    with pytest.raises(ShapeError, match=r"<path>: more than 100 points in one path"):
        _parse(f'{SVG_OPEN}<path d="M0 0{" l1 0" * 150}"/></svg>')


def test_a_polygon_too_long_for_one_outline_is_refused_unparsed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The one-outline limit, as the walk counts an outline and as the geometry counts numbers.
    monkeypatch.setattr(drawing, "MAX_OUTLINE_POINTS", 100)
    monkeypatch.setattr(geometry, "MAX_OUTLINE_POINTS", 100)

    def unexpected(points: list[Point], closed: bool) -> list[PenOp]:
        raise AssertionError(f"{len(points)} points were parsed")

    assert len(_parse(f'{SVG_OPEN}<polygon points="{"1,1 " * 100}"/></svg>').paints) == 1
    # More than two numbers for each point allowed are refused before any becomes a point.
    monkeypatch.setattr(geometry, "_polygon", unexpected)
    with pytest.raises(ShapeError, match=r"line 1: <polyline>: more than 100 points; simplify"):
        _parse(f'{SVG_OPEN}<polyline points="{"1,1 " * 101}"/></svg>')


def test_compressed_svg_is_refused() -> None:
    data = gzip.compress(f"{SVG_OPEN}</svg>".encode())
    with pytest.raises(ShapeError, match=r"\.svgz\) is not supported"):
        parse_svg(data, "t.svgz")


@pytest.mark.parametrize(
    ("body", "match"),
    [
        ('<rect width="2" height="abc"/>', r"line 2: <rect>: height='abc' is not a length"),
        ('<rect width="-2" height="2"/>', r"line 2: <rect>: width='-2' must not be negative"),
        ('<circle r="2em"/>', r"<circle>: r='2em' is not a length"),
        ('<path d="M 0 0 L 5"/>', r"line 2: <path>: bad path data"),
        ('<path d="L 0 0"/>', r"<path>: bad path data: Path must start with a moveto"),
        ('<path d="M 0 0 A 1 1 0 2 1 3 3"/>', r"<path>: bad path data"),
        ('<path d="M 0 0 L 1e999 0"/>', r"<path>: path data has a number too large"),
        ('<path d="M 1 1 A 1e300 1e300 0 1 1 5 5"/>', r"<path>: an arc .* radii too small or"),
        ('<path d="M 1 1 A 1 1e-300 0 1 1 5 5"/>', r"<path>: an arc .* radii too small or"),
        ('<polygon points="1,2 3"/>', r"<polygon>: points has an odd count"),
        ('<polyline points="1,2 x"/>', r"<polyline>: points '1,2 x' is not a list of numbers"),
        ('<rect width="2" height="2" fill="url(#g)"/>', r"<rect>: fill 'url\(#g\)' .*gradient"),
        ('<rect width="2" height="2" fill="bluish"/>', r"<rect>: fill 'bluish' is not a colour"),
        ('<rect width="2" height="2" opacity="0.5"/>', r"<rect>: opacity=0.5 is partial"),
        ('<rect width="2" height="2" style="fill-opacity:50%"/>', r"fill-opacity=50% is partial"),
        ('<rect width="2" height="2" fill="#0008"/>', r"<rect>: fill '#0008' is partly"),
        ('<g clip-path="url(#c)"><rect width="2" height="2"/></g>', r"<g>: clip-path"),
        ('<line x2="5" stroke="red" stroke-dasharray="2 1"/>', r"<line>: stroke-dasharray"),
        ('<rect width="2" height="2" fill-rule="odd"/>', r"<rect>: fill-rule='odd'; use one"),
        ('<text x="1" y="1">hi</text>', r"line 2: <text> is not supported: convert the text"),
        ('<use href="#a"/>', r"<use> is not supported"),
        ('<image href="http://example.com/a.png"/>', r"<image> is not supported"),
        ("<style>rect { fill: red }</style>", r"line 2: <style>: CSS style sheets"),
        ('<rect width="2" height="2"', r"line 2, column \d+: not well-formed XML"),
    ],
)
def test_malformed_or_unsupported_input_names_the_element(body: str, match: str) -> None:
    with pytest.raises(ShapeError, match=match):
        _parse(f"{SVG_OPEN}\n{body}</svg>")


def test_editor_elements_and_metadata_are_ignored() -> None:
    text = (
        '<svg xmlns="http://www.w3.org/2000/svg"'
        ' xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" viewBox="0 0 20 16">'
        '<inkscape:grid type="xygrid"/><title>t</title><metadata><x/></metadata>'
        '<defs><linearGradient id="g"/></defs><style>  </style>'
        '<rect width="2" height="2" inkscape:label="box" fill="white"/></svg>'
    )
    assert [paint.lightness for paint in _parse(text).paints] == [1.0]


def test_not_an_svg_root_is_refused() -> None:
    with pytest.raises(ShapeError, match="root element is <html>, not <svg>"):
        _parse("<html/>")


# ---------------------------------------------------------------- from the command line


def _render(tmp_path: Path, drawing: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    argv = ["render", "--svg", str(drawing), "--stills", str(tmp_path / "stills")]
    code = main([*argv, "-o", str(tmp_path / "out.mp4")])
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    "content",
    [BILLION_LAUGHS, f"{SVG_OPEN}<rect width='1' height='x'/></svg>", "not xml at all"],
)
def test_hostile_svg_from_the_cli_is_one_error_line_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str
) -> None:
    drawing = tmp_path / "hostile.svg"
    drawing.write_text(content, encoding="utf-8")
    manifest = tmp_path / "out.json"
    manifest.write_text('{"old": true}', encoding="utf-8")
    with pytest.raises(SystemExit) as exit_info:
        _render(tmp_path, drawing, capsys)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"afterimage-video: error: {drawing}")
    assert "Traceback" not in err[0]
    assert json.loads(manifest.read_text(encoding="utf-8")) == {"old": True}
    assert not (tmp_path / "stills").exists()


@pytest.mark.slow
def test_a_good_svg_from_the_cli_renders(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    drawing = write_svg(tmp_path, '<rect width="4" height="4" fill="white"/>')
    assert _render(tmp_path, drawing, capsys)[0] == 0
    assert (tmp_path / "stills" / "target-1.png").exists()


def test_an_unnamespaced_child_of_an_svg_root_is_foreign() -> None:
    text = f'{SVG_OPEN}<rect xmlns="" width="2" height="2"/><rect width="2" height="2"/></svg>'
    assert len(_parse(text).paints) == 1


def test_a_file_without_xmlns_is_read_as_svg() -> None:
    drawing = _parse('<svg viewBox="0 0 4 4"><rect width="2" height="2" fill="white"/></svg>')
    assert [paint.lightness for paint in drawing.paints] == [1.0]


# ---------------------------------------------------------------- encodings

RECT = '<rect width="2" height="2" fill="white"/>'


def _declared(encoding: str, text_encoding: str = "utf-8") -> bytes:
    text = f'<?xml version="1.0" encoding="{encoding}"?>{SVG_OPEN}{RECT}</svg>'
    return text.encode(text_encoding)


@pytest.mark.parametrize(
    "encoding",
    ["x", "rot13", "hex", "base64", "zlib", "UTF-32", "utf-7", "idna", "cp1252", "utf-8-sig"],
)
def test_an_encoding_expat_cannot_read_itself_is_refused(encoding: str) -> None:
    with pytest.raises(ShapeError, match=rf"^t.svg: unsupported encoding '{encoding}' in the XML"):
        parse_svg(_declared(encoding), "t.svg")


@pytest.mark.parametrize(
    ("encoding", "text_encoding"),
    [
        ("UTF-8", "utf-8"),
        ("utf-8", "utf-8"),
        ("utf8", "utf-8"),
        ("ISO-8859-1", "latin-1"),
        ("latin1", "latin-1"),
        ("US-ASCII", "ascii"),
        ("ascii", "ascii"),
        ("UTF-16", "utf-16"),
        ("UTF-16LE", "utf-16-le"),
        ("UTF-16BE", "utf-16-be"),
    ],
)
def test_the_encodings_expat_reads_and_their_aliases(encoding: str, text_encoding: str) -> None:
    drawing = parse_svg(_declared(encoding, text_encoding), "t.svg")
    assert [paint.lightness for paint in drawing.paints] == [1.0]


def test_a_latin1_document_keeps_its_characters() -> None:
    text = f'<?xml version="1.0" encoding="latin1"?>{SVG_OPEN}<desc>caf\xe9</desc>{RECT}</svg>'
    assert len(parse_svg(text.encode("latin-1"), "t.svg").paints) == 1


def test_an_unsupported_encoding_in_utf16_text_is_refused_too() -> None:
    with pytest.raises(ShapeError, match="unsupported encoding 'x'"):
        parse_svg(_declared("x", "utf-16"), "t.svg")


def test_a_declaration_that_does_not_match_the_bytes_is_an_xml_error() -> None:
    with pytest.raises(ShapeError, match="encoding specified in XML declaration is incorrect"):
        parse_svg(_declared("UTF-16", "utf-8"), "t.svg")


def test_an_unsupported_encoding_from_the_cli_is_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    drawing = tmp_path / "e.svg"
    drawing.write_bytes(_declared("x"))
    out = tmp_path / "k.json"
    with pytest.raises(SystemExit) as exit_info:
        main(["render", "--svg", str(drawing), "-o", str(out)])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"afterimage-video: error: {drawing}: unsupported encoding 'x' in the XML declaration;"
        " save the file as UTF-8 (UTF-8, UTF-16, ISO-8859-1 and US-ASCII are read)"
    ]
    assert not out.exists()


# ---------------------------------------------------------------- malformed XML names the element


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            f'{SVG_OPEN}\n<g>\n  <rect width="5" height="5"></svg>',
            "t.svg line 3, column 32: not well-formed XML: mismatched tag:"
            " </svg> closes <rect> opened at line 3, column 3",
        ),
        (
            f'{SVG_OPEN}<g>\n<rect width="5" height="5"\n</g></svg>',
            "t.svg line 3, column 1: not well-formed XML: not well-formed (invalid token)"
            " in <rect> starting at line 2, column 1",
        ),
        (
            f"{SVG_OPEN}\n<desc>caf\u00e9 &nbsp;</desc></svg>",
            "t.svg line 2, column 12: not well-formed XML: undefined entity"
            " inside <desc> opened at line 2, column 1",
        ),
        (
            f"{SVG_OPEN}<g>",
            "t.svg line 1, column 64: not well-formed XML: no element found"
            " inside <g> opened at line 1, column 61",
        ),
    ],
)
def test_malformed_xml_names_the_element(text: str, message: str) -> None:
    with pytest.raises(ShapeError) as raised:
        _parse(text)
    assert str(raised.value) == message


def test_a_mismatched_tag_in_utf16_is_named_too() -> None:
    # expat counts the byte-order mark as the first column.
    data = f"{SVG_OPEN}<g><rect/></svg>".encode("utf-16")
    with pytest.raises(ShapeError, match=r"</svg> closes <g> opened at line 1, column 62$"):
        parse_svg(data, "t.svg")


# ---------------------------------------------------------------- coordinates


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            '<circle cx="5" cy="5" r="1e308" fill="white"/>',
            "t.svg line 1: <circle>: a coordinate beyond +-1e15 user units; scale the drawing down",
        ),
        (
            '<rect x="1e308" width="1e308" height="1" fill="white"/>',
            "t.svg line 1: <rect>: a coordinate beyond +-1e15 user units; scale the drawing down",
        ),
        (
            '<g transform="scale(1e10)"><rect width="1e10" height="1" fill="white"/></g>',
            "t.svg line 1: <rect>: a coordinate beyond +-1e15 user units after transforms;"
            " scale the drawing down",
        ),
        (
            '<path d="M0 0 L 1 1" stroke="white" stroke-width="1e308"/>',
            "t.svg line 1: <path> stroke: a coordinate beyond +-1e15 user units with its width"
            " and transforms; scale the drawing down",
        ),
    ],
)
def test_coordinates_too_large_to_sum_are_refused_naming_the_element(
    body: str, message: str
) -> None:
    with pytest.raises(ShapeError) as raised:
        _parse(f"{SVG_OPEN}{body}</svg>")
    assert str(raised.value) == message


def test_coordinates_at_the_limit_are_drawn(tmp_path: Path) -> None:
    # Two shapes 2e15 apart: each coordinate within the limit, their distance finite.
    body = '<rect x="-1e15" width="1e14" height="1e14" fill="white"/>'
    body += '<rect x="9e14" width="1e14" height="1e14" fill="white"/>'
    ranks = target_grid(SvgTarget(write_svg(tmp_path, body), fit=20), SMALL, 2)
    assert (ranks[:, 0] == 2).any() and (ranks[:, -1] == 2).any()


@pytest.mark.parametrize(
    "body",
    [
        '<rect width="1e-310" height="1e-310" fill="white"/>',
        '<path d="M 0 0 L 1e-310 1e-310" stroke="white" stroke-width="1e-310"/>',
    ],
)
def test_a_drawing_too_small_to_scale_is_refused(tmp_path: Path, body: str) -> None:
    with pytest.raises(ShapeError, match=r"too small to be scaled|draws nothing"):
        target_grid(SvgTarget(write_svg(tmp_path, body)), SMALL, 2)


def test_a_curved_hairline_stroke_is_flattened_without_overflow(tmp_path: Path) -> None:
    # Half the width is the flattening step: 30 units / 5e-309 overflows to infinity.
    body = '<path d="M 0 0 C 5 10 15 10 20 0" fill="none" stroke="white" stroke-width="1e-308"/>'
    with pytest.raises(ShapeError, match=r"covers no cell|draws nothing"):
        target_grid(SvgTarget(write_svg(tmp_path, body)), SMALL, 2)
