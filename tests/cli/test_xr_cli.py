"""`xr` on the command line: one self-contained page, the player's data and where the quads
stand, as the glTF scene of the same sequence has them; an error line and nothing written
for what a page cannot use."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from errorlines import the_error_line
from gltfread import read_scene
from pagedata import page_data
from playlists import write_playlist

from afterimage_video.cli.main import main

QUICK = ["--pattern", "checkerboard", "--size", "160x120", "--square", "10", "--blur", "5"]


def test_the_page_holds_the_players_data_and_the_scenes_quad(tmp_path: Path) -> None:
    args = [*QUICK, "--display", "paper-macbook", "--bias-seconds", "2", "--loop", "2"]
    page, scene = tmp_path / "show.html", tmp_path / "scene.glb"
    assert main(["xr", *args, "--xr-distance", "0.75", "-o", str(page)]) == 0
    assert main(["render", *args, "--xr-distance", "0.75", "-o", str(scene)]) == 0
    data = page_data(page)
    assert [s["image"] for s in data["segments"]] == ["bias", "trigger-1"] * 2
    xr = data["xr"]
    assert xr["viewing"] == "227@50" and xr["distance_m"] == 0.75  # the display's viewing
    # 160 px at 227 dpi seen from 50 cm, at 0.75 m: the same angle.
    width_cm = 160 / 227 * 2.54
    assert xr["quad_m"][0] == pytest.approx(0.75 * width_cm / 50, rel=1e-9)
    assert xr["degrees"][0] == pytest.approx(math.degrees(2 * math.atan(width_cm / 100)), abs=1e-4)
    extras = read_scene(scene).node("afterimage")[1]["extras"]
    assert extras["quad_m"] == pytest.approx(xr["quad_m"], abs=1e-6)
    html = page.read_text()
    # Self-contained: three.js, the engine, the player and xr.js inline, nothing outside.
    assert "var THREE=" in html and "AfterimageEngine" in html and "window.afterimage" in html
    assert "Enter VR" in html
    assert not re.search(r'(src|href)="(?!data:)', html)


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["--fps", "60"], "--fps is for video files"),
        (["--xr-distance", "200"], "the quads stand 0.1..100 m"),
        (["--loop", "0"], "--loop 0 (forever) is for GIF"),
    ],
)
def test_what_a_page_cannot_use_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], says: str
) -> None:
    out = tmp_path / "x.html"
    with pytest.raises(SystemExit) as stopped:
        main(["xr", *QUICK, *args, "-o", str(out)])
    assert stopped.value.code == 2
    assert says in the_error_line(capsys.readouterr().err)
    assert not out.exists()


def test_the_page_must_be_html(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with pytest.raises(SystemExit):
        main(["xr", *QUICK, "-o", str(tmp_path / "x.glb")])
    assert "give the page to write, -o OUT.html" in the_error_line(capsys.readouterr().err)


def test_a_playlist_plays_as_the_players_page_of_it_at_its_angle(tmp_path: Path) -> None:
    # 227 dpi from 50 cm and 454 dpi from 25 cm: one pixel, one angle.
    show = write_playlist(tmp_path, ("227@50", "454@25"))
    page, player = tmp_path / "show.html", tmp_path / "player.html"
    assert main(["xr", "--playlist", str(show), "--xr-distance", "2", "-o", str(page)]) == 0
    assert main(["player", "--playlist", str(show), "-o", str(player)]) == 0
    data, played = page_data(page), page_data(player)
    assert data["title"] == "room 2"
    assert data["segments"] == played["segments"] and data["images"] == played["images"]
    assert [s["image"] for s in data["segments"]][:4] == [
        "item-1/bias", "item-1/trigger-1", "item-1/rest", "item-1/bias",
    ]  # fmt: skip
    width_cm = 160 / 227 * 2.54
    assert data["xr"]["viewing"] == "227@50" and data["xr"]["distance_m"] == 2
    assert data["xr"]["quad_m"][0] == pytest.approx(2 * width_cm / 50, rel=1e-9)


@pytest.mark.parametrize(
    ("extra", "viewings", "says"),
    [
        ([], ("227@50", "98@60"), "items[2]: two.toml is made to be seen at 98@60, the first"),
        (["--seed", "3"], ("98@60", "98@60"), "--playlist with --seed"),
        (["--fps", "60"], ("98@60", "98@60"), "--fps is for video files"),
    ],
)
def test_a_playlist_it_cannot_show_is_refused(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    extra: list[str],
    viewings: tuple[str, str],
    says: str,
) -> None:
    show, out = write_playlist(tmp_path, viewings), tmp_path / "x.html"
    with pytest.raises(SystemExit) as stopped:
        main(["xr", "--playlist", str(show), *extra, "-o", str(out)])
    assert stopped.value.code == 2
    assert says in the_error_line(capsys.readouterr().err)
    assert not out.exists()
