"""ffmpeg fed through pipes: every input arrives whole, each is made once ffmpeg runs, and a
failure is one error in ffmpeg's words, with no process left behind."""

from __future__ import annotations

import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from afterimage_video.errors import OutputError
from afterimage_video.output.encoders import ffmpeg_exe
from afterimage_video.output.piping import run_on_piped_inputs

SIZE = (16, 8)
FRAME = SIZE[0] * SIZE[1] * 3  # one rgb24 picture


def copy_command(folder: Path) -> Callable[[Sequence[str]], list[str]]:
    """Each piped rgb24 picture written back out, raw, to a file of its own."""

    def command_for(inputs: Sequence[str]) -> list[str]:
        command = [ffmpeg_exe(), "-hide_banner", "-loglevel", "error"]
        for source in inputs:
            command += ["-f", "rawvideo", "-pix_fmt", "rgb24", "-s", "16x8", "-i", source]
        for index in range(len(inputs)):
            command += ["-map", f"{index}:v", "-c:v", "rawvideo", "-f", "rawvideo"]
            command += ["-y", str(folder / f"{index}.rgb")]
        return command

    return command_for


def test_every_input_arrives_whole_and_is_made_while_ffmpeg_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    started: list[subprocess.Popen[bytes]] = []
    real_popen = subprocess.Popen

    def popen(*args: object, **kwargs: object) -> subprocess.Popen[bytes]:
        started.append(real_popen(*args, **kwargs))  # type: ignore[call-overload]
        return started[-1]

    monkeypatch.setattr(subprocess, "Popen", popen)
    made: list[tuple[int, bool]] = []

    def picture(value: int) -> object:
        def make() -> bytes:
            made.append((value, bool(started) and started[0].poll() is None))
            return bytes([value]) * FRAME

        return make

    run_on_piped_inputs(copy_command(tmp_path), [picture(v) for v in (10, 20, 30)], "copying")
    assert made == [(10, True), (20, True), (30, True)]  # in order, ffmpeg already running
    for index, value in enumerate((10, 20, 30)):
        assert (tmp_path / f"{index}.rgb").read_bytes() == bytes([value]) * FRAME


def test_a_failing_ffmpeg_is_one_error_in_its_words(tmp_path: Path) -> None:
    def command_for(inputs: Sequence[str]) -> list[str]:
        command = copy_command(tmp_path)(inputs)
        return [*command[:-1], str(tmp_path / "no such folder" / "0.rgb")]

    pictures = [lambda: bytes(FRAME), lambda: bytes(FRAME)]
    expected = r"^ffmpeg failed while copying: Error opening output files: No such file"
    with pytest.raises(OutputError, match=expected):
        run_on_piped_inputs(command_for, pictures, "copying")


def test_an_input_that_cannot_be_made_stops_ffmpeg(tmp_path: Path) -> None:
    def broken() -> bytes:
        raise OutputError("the picture cannot be made")

    with pytest.raises(OutputError, match="cannot be made"):
        run_on_piped_inputs(copy_command(tmp_path), [lambda: bytes(FRAME), broken], "copying")
    assert not (tmp_path / "1.rgb").exists() or (tmp_path / "1.rgb").stat().st_size == 0
