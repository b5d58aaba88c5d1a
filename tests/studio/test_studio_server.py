"""The studio's server from outside a browser: the guard, the bounds, the routes' answers, and
how it ends. Every request goes to 127.0.0.1."""

from __future__ import annotations

import io
import json
import subprocess
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image
from studio_helpers import Studio, start_studio, stop_studio

HELLO = {"title": "t", "targets": [{"text": "hello"}], "rules": "f6", "seed": 1}


def render_body(settings: dict[str, object]) -> bytes:
    return json.dumps({"settings": settings}).encode()


def test_its_own_page_is_answered(studio: Studio) -> None:
    status, body = studio.request("POST", "/api/render", render_body(HELLO), studio.own_headers())
    assert status == 200
    answer = json.loads(body)
    assert answer["ok"] and set(answer["images"]) == {"bias", "trigger-1", "target-1", "preview-1"}
    status, png = studio.request("GET", answer["images"]["bias"], headers=studio.own_headers())
    assert status == 200 and png.startswith(b"\x89PNG")


def test_a_request_without_the_token_is_refused(studio: Studio) -> None:
    headers = studio.own_headers()
    del headers["Cookie"]
    for method, path in (("GET", "/"), ("GET", "/static/studio.js"), ("POST", "/api/render")):
        status, body = studio.request(method, path, render_body(HELLO), headers)
        assert status == 403, path
        assert b"no token" in body
    wrong = {**headers, "Cookie": "afterimage-studio-token=guessed"}
    assert studio.request("GET", "/", headers=wrong)[0] == 403
    # The printed address's token is taken once and kept as a cookie.
    status, _ = studio.request("GET", f"/?token={studio.token}", headers=headers)
    assert status == 303


@pytest.mark.parametrize("host", ["evil.example", f"evil.example:{0}", "127.0.0.2:{port}"])
def test_a_foreign_host_header_is_refused_token_or_not(studio: Studio, host: str) -> None:
    headers = {**studio.own_headers(), "Host": host.format(port=studio.port)}
    status, body = studio.request("GET", "/", headers=headers)
    assert status == 403
    assert b"DNS rebinding" in body
    status, _ = studio.request("GET", f"/?token={studio.token}", headers=headers)
    assert status == 403


def test_a_cross_origin_post_is_refused(studio: Studio) -> None:
    for origin in ("http://evil.example", "null", f"http://127.0.0.1:{studio.port + 1}"):
        headers = {**studio.own_headers(), "Origin": origin}
        status, body = studio.request("POST", "/api/render", render_body(HELLO), headers)
        assert status == 403 and b"refused" in body
    no_origin = studio.own_headers()
    del no_origin["Origin"]
    assert studio.request("POST", "/api/render", render_body(HELLO), no_origin)[0] == 403
    cross_site = {**studio.own_headers(), "Sec-Fetch-Site": "cross-site"}
    assert studio.request("POST", "/api/render", render_body(HELLO), cross_site)[0] == 403


def test_uploads_keep_the_command_lines_bounds_and_the_servers_names(studio: Studio) -> None:
    headers = studio.own_headers()
    big = b"1" * (1024 * 1024 + 1)  # an ASCII grid is read to 1 MiB
    status, body = studio.request("POST", "/api/upload?kind=grid&name=g.txt", big, headers)
    assert status == 200
    assert json.loads(body) == {
        "ok": False,
        "error": {
            "message": "'g.txt': larger than 1,048,576 bytes, the limit for ASCII grid files",
            "field": "upload",
        },
    }
    grid = b"111\n121\n111\n"
    name = "../../etc/passwd.txt"
    status, body = studio.request("POST", f"/api/upload?kind=grid&name={name}", grid, headers)
    stored = json.loads(body)["name"]
    assert stored.startswith("files/passwd-") and stored.endswith(".txt")
    assert (studio.out / stored).read_bytes() == grid
    status, body = studio.request("POST", "/api/upload?kind=font&name=x.exe", b"x", headers)
    assert "a font file ends in .ttf" in json.loads(body)["error"]["message"]


def test_the_client_names_no_path_the_server_reads(studio: Studio) -> None:
    for font in ("/etc/passwd", "../outside.ttf", "files/../../x-0123456789ab.ttf"):
        settings = {**HELLO, "targets": [{"text": "hi", "font": font}]}
        status, body = studio.request(
            "POST", "/api/render", render_body(settings), studio.own_headers()
        )
        answer = json.loads(body)
        assert status == 200 and not answer["ok"]
        assert answer["error"]["field"] == "target-1"
        assert "name a file uploaded to the studio" in answer["error"]["message"]
    assert studio.request("GET", "/download/..%2f..%2fetc%2fpasswd", headers=studio.own_headers())[
        0
    ] in (403, 404)


def test_bad_settings_get_the_messages_of_the_command_line(studio: Studio) -> None:
    cases = {
        "seed": -1,
        "square": 5,
        "size": "800x",
        "rules": "f9",
    }
    for key, value in cases.items():
        status, body = studio.request(
            "POST", "/api/render", render_body({**HELLO, key: value}), studio.own_headers()
        )
        answer = json.loads(body)
        assert status == 200 and not answer["ok"], key
        assert answer["error"]["field"] == key, answer
        assert f"key {key!r}" in answer["error"]["message"]
    for junk in (b"not json", b"[1, 2]", json.dumps({"settings": [1]}).encode()):
        status, body = studio.request("POST", "/api/render", junk, studio.own_headers())
        assert status == 200 and not json.loads(body)["ok"]


ODD_SETTINGS = [
    {"targets": "hello"},
    {"targets": [1, None]},
    {"targets": [{"text": 5}]},
    {"targets": [{"text": "a", "svg": "b"}]},
    {"targets": [{"pattern": "checkerboard", "symbol": {"text": {"x": 1}}}]},
    {"targets": [{"text": "a", "offset": [1, 2, 3]}]},
    {"targets": [{"text": "a", "letter_height": 1e308}]},
    {"seed": "abc"},
    {"seed": 2**70},
    {"size": [1, 2, 3]},
    {"size": "99999x99999"},
    {"rules": 5},
    {"rules": "files/x.toml"},
    {"display": "nowhere"},
    {"viewing": "x@y"},
    {"fps": 0},
    {"trigger_seconds": [[1]]},
    {"bias_seconds": -1},
    {"title": 5},
    {"title": ""},
    {"loop": 0},
    {"whatever": 1},
    {
        "title": "deep",
        "description": [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]],
    },
]


@pytest.mark.parametrize("odd", ODD_SETTINGS, ids=[json.dumps(s)[:40] for s in ODD_SETTINGS])
def test_odd_settings_get_a_message_never_a_500(studio: Studio, odd: dict[str, object]) -> None:
    settings = {**HELLO, **odd}
    for path in ("/api/render", "/api/audit", "/api/player"):
        status, body = studio.request("POST", path, render_body(settings), studio.own_headers())
        assert status == 200, (path, body)
        answer = json.loads(body)
        assert not answer["ok"] and answer["error"]["message"], (path, answer)
    assert studio.request("POST", "/api/render", render_body(HELLO), studio.own_headers())[0] == 200


def test_colour_settings_render_in_colour_and_audit_every_view(studio: Studio) -> None:
    colour = {**HELLO, "channels": "rgb", "text_colour": "cyan", "background_colour": "white"}
    status, body = studio.request("POST", "/api/render", render_body(colour), studio.own_headers())
    answer = json.loads(body)
    assert status == 200 and answer["ok"], answer
    _, png = studio.request("GET", answer["images"]["bias"], headers=studio.own_headers())
    bias = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    assert (bias[..., 0] != bias[..., 1]).mean() > 0.1  # each channel its own choices
    target = answer["audit"]["targets"][0]
    assert answer["audit"]["exclusive"] and target["exclusive"]
    views = ("red", "green", "blue", "luminance")
    assert set(views) <= set(target["afterimage"]["views"])
    # The page's summary of an image: its strongest view, here the red channel, the word's.
    assert target["afterimage"]["view"] == "red"
    assert target["afterimage"]["score"] == target["afterimage"]["views"]["red"]["score"]
    for key, value in (("text_colour", "purple-ish"), ("channels", "cmyk")):
        _, body = studio.request(
            "POST", "/api/render", render_body({**colour, key: value}), studio.own_headers()
        )
        answer = json.loads(body)
        assert not answer["ok"] and answer["error"]["field"] == key, answer


def finished(studio: Studio, job: dict[str, Any]) -> dict[str, Any]:
    """An export's job once it is no longer running (a minute at most), as the page polls it."""
    for _ in range(600):
        if job["state"] != "running":
            break
        time.sleep(0.1)
        answer = studio.request("GET", f"/api/jobs/{job['id']}", headers=studio.own_headers())
        job = json.loads(answer[1])
    return job


def exported(studio: Studio, settings: dict[str, object], fmt: str) -> Path:
    """An export asked for as the page asks, waited for; the file it wrote."""
    body = json.dumps({"settings": settings, "format": fmt}).encode()
    _, answer = studio.request("POST", "/api/export", body, studio.own_headers())
    job = finished(studio, json.loads(answer)["job"])
    assert job["state"] == "done", job
    return studio.out / job["file"]


def frames(video: Path) -> bytes:
    """Every frame as RGB, decoded by Debian's ffmpeg."""
    done = subprocess.run(
        [
            "/usr/bin/ffmpeg",
            "-v",
            "error",
            "-i",
            str(video),
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ],
        capture_output=True,
        check=True,
    )
    return done.stdout


def test_an_exported_preset_renders_as_the_studio_showed_it(studio: Studio, tmp_path: Path) -> None:
    grid = b"2222\n2112\n2222\n"
    _, body = studio.request(
        "POST", "/api/upload?kind=grid&name=box.txt", grid, studio.own_headers()
    )
    stored = json.loads(body)["name"]
    settings = {
        "title": "round trip",
        "targets": [{"text": "hi", "offset": [1, -1]}, {"grid": stored}],
        "rules": "f6",
        "seed": 9,
        "size": "400x300",
        "square": 20,
        "blur": 9,
        "bias_seconds": 1,
        "trigger_seconds": [0.5, 1],
    }
    preset = exported(studio, settings, "preset")
    video = exported(studio, settings, "mp4")
    assert preset.name == "hi-f6-seed9.toml" and preset.parent == studio.out
    assert tomllib.loads(preset.read_text()) == settings  # every key, and nothing else
    stills, again = tmp_path / "stills", tmp_path / "again.mp4"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "afterimage_video",
            "render",
            str(preset),
            "--stills",
            str(stills),
            "-o",
            str(again),
        ],
        check=True,
        capture_output=True,
    )
    assert frames(again) == frames(video)  # frame for frame
    _, body = studio.request("POST", "/api/render", render_body(settings), studio.own_headers())
    shown = json.loads(body)["images"]
    for name in ("bias", "trigger-1", "trigger-2", "target-1", "target-2"):
        png = studio.request("GET", shown[name], headers=studio.own_headers())[1]
        by_render = np.asarray(Image.open(stills / f"{name}.png"))
        # The page's PNG is grey or indexed where it may be: the same pixels.
        shown_pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
        assert np.array_equal(shown_pixels, by_render), name
    from afterimage_video.api.sequence import Sequence

    through_api = tmp_path / "api"
    Sequence(settings, studio.out).save_stills(through_api)
    for still in stills.iterdir():  # the stills to the byte
        assert (through_api / still.name).read_bytes() == still.read_bytes()


def test_a_preset_opens_with_every_setting_and_ctrl_c_ends_it_in_one_line(tmp_path: Path) -> None:
    studio = start_studio(tmp_path / "out", "video-example-2-f1-symbol-pattern", "--port", "0")
    status, page = studio.request("GET", "/", headers=studio.own_headers())
    assert status == 200
    data = page.split(b'id="studio-data">')[1].split(b"</script>")[0]
    settings = json.loads(data)["settings"]
    status, printed = stop_studio(studio)
    assert status == 0
    assert printed == "afterimage-video: studio stopped\n"  # its one line after the address
    shipped = Path(__file__).parents[2] / "presets" / "video-example-2-f1-symbol-pattern.toml"
    preset = tomllib.loads(shipped.read_text())
    symbol = settings["targets"][0].pop("symbol")
    preset["targets"][0].pop("symbol")
    assert settings == preset
    assert symbol.startswith("files/symbol-") and symbol.endswith(".svg")
    drawing = shipped.parent / "shapes" / "symbol.svg"
    assert (studio.out / symbol).read_bytes() == drawing.read_bytes()


@pytest.mark.slow  # a studio of its own, started and stopped: about 2 s
def test_an_export_that_ffmpeg_crashes_on_is_told_as_a_fault_with_its_command(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """As render tells it: the page gets the error, the command and the request for a
    report; the studio's terminal the traceback besides; the studio goes on."""
    from afterimage_video.output.ffmpeg.encoders import ffmpeg_exe

    crashing = tmp_path / "ffmpeg"  # the real ffmpeg, crashing when asked to code a picture
    crashing.write_text(
        "#!/bin/sh\n"
        'case " $* " in *" -frames:v "*) cat > /dev/null; kill -SEGV $$;; esac\n'
        f'exec "{ffmpeg_exe()}" "$@"\n'
    )
    crashing.chmod(0o755)
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(crashing))
    studio = start_studio(tmp_path / "out", "--port", "0")
    try:
        settings = {**HELLO, "size": "320x240", "square": 16}
        body = json.dumps({"settings": settings, "format": "mp4"}).encode()
        answer = studio.request("POST", "/api/export", body, studio.own_headers())
        job = finished(studio, json.loads(answer[1])["job"])
        rendered = studio.request("POST", "/api/render", render_body(HELLO), studio.own_headers())
    finally:
        status, printed = stop_studio(studio)
    assert job["state"] == "error"
    error, command, request = job["error"].splitlines()
    assert error.startswith("afterimage-video: internal error: ")
    assert "ffmpeg crashed (SIGSEGV" in error
    assert command.startswith("afterimage-video: the command was: ") and " -c:v libx264" in command
    assert request.endswith("please report it with the lines above")
    assert rendered[0] == 200  # the studio goes on
    assert status == 0
    assert printed.startswith("Traceback (most recent call last):")
    assert job["error"] in printed
    assert list((tmp_path / "out").glob("*.mp4")) == []  # nothing half-written


def export_answer(studio: Studio, settings: dict[str, object], fmt: str) -> dict:
    body = json.dumps({"settings": settings, "format": fmt}).encode()
    status, answer = studio.request("POST", "/api/export", body, studio.own_headers())
    assert status == 200
    found: dict = json.loads(answer)
    return found


def test_a_scene_or_xr_export_of_bad_settings_gets_the_command_lines_message(
    studio: Studio, tmp_path: Path
) -> None:
    unknown = export_answer(studio, HELLO, "obj")
    assert not unknown["ok"]
    assert unknown["error"]["message"] == (
        "export format 'obj': give one of mp4, gif, mov, glb, player, xr, preset"
    )
    for fmt in ("glb", "xr"):
        answer = export_answer(studio, {**HELLO, "seed": -1}, fmt)
        assert not answer["ok"] and answer["error"]["field"] == "seed"
        assert answer["error"]["message"].startswith("key 'seed': seed -1 is outside 0..")
    # A word too wide for the grid fails as the export renders it: the job says what
    # render says, and nothing is written.
    word = "helloworldlongword"
    said = subprocess.run(
        [sys.executable, "-m", "afterimage_video", "render", "--text", word, "-o", "x.glb"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert said.returncode == 2
    message = the_error_line(said.stderr).removeprefix("afterimage-video: error: ")
    for fmt in ("glb", "xr"):
        job = finished(
            studio, export_answer(studio, {**HELLO, "targets": [{"text": word}]}, fmt)["job"]
        )
        assert (job["state"], job["error"], job["download"]) == ("error", message, None)
    assert list(studio.out.glob("helloworldlongword*")) == []
