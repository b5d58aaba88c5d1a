"""ffmpeg fed through pipes: every input arrives whole, each is made once ffmpeg runs, and a
failure is one error in ffmpeg's words, with no process left behind. ffmpeg is given only what
this program made, so its failure is an internal error that carries the command (a crash, a
killing, a refusal of what it was given), whichever way ffmpeg was run; a failure the user can
do something about (a file that cannot be written, memory, an ffmpeg that lacks an option) is
an OutputError."""

from __future__ import annotations

import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from afterimage_video.errors import InternalError, OutputError
from afterimage_video.output.ffmpeg.encoders import ffmpeg_exe
from afterimage_video.output.ffmpeg.piping import (
    ffmpeg_reason,
    run_fed,
    run_ffmpeg,
    run_on_piped_inputs,
)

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


def test_an_output_ffmpeg_cannot_open_is_one_output_error_in_its_words(tmp_path: Path) -> None:
    def command_for(inputs: Sequence[str]) -> list[str]:
        command = copy_command(tmp_path)(inputs)
        return [*command[:-1], str(tmp_path / "no such folder" / "0.rgb")]

    pictures = [lambda: bytes(FRAME), lambda: bytes(FRAME)]
    expected = r"^ffmpeg failed while copying: Error opening output .*/no such folder/0\.rgb: No"
    with pytest.raises(OutputError, match=expected):
        run_on_piped_inputs(command_for, pictures, "copying")


def test_an_input_that_cannot_be_made_stops_ffmpeg(tmp_path: Path) -> None:
    def broken() -> bytes:
        raise OutputError("the picture cannot be made")

    with pytest.raises(OutputError, match="cannot be made"):
        run_on_piped_inputs(copy_command(tmp_path), [lambda: bytes(FRAME), broken], "copying")
    assert not (tmp_path / "1.rgb").exists() or (tmp_path / "1.rgb").stat().st_size == 0


def ending_with(folder: Path, how: str) -> Path:
    """A stand-in for ffmpeg that reads its input, then ends as the shell line `how` says."""
    script = folder / "ffmpeg"
    script.write_text(f"#!/bin/sh\ncat > /dev/null\n{how}\n")
    script.chmod(0o755)
    return script


RUNS: dict[str, Callable[[list[str]], None]] = {
    "in memory": lambda command: (run_ffmpeg(command, bytes(FRAME), "coding an image"), None)[1],
    "fed": lambda command: run_fed(
        command, lambda stdin: stdin.write(bytes(FRAME)), Path("x.mkv"), "coding an image"
    ),
    "piped": lambda command: run_on_piped_inputs(
        lambda names: [*command, *names], [lambda: bytes(FRAME)], "coding an image"
    ),
}


@pytest.mark.parametrize("run", list(RUNS))
@pytest.mark.parametrize(
    ("how", "said"),
    [
        ("kill -SEGV $$", "ffmpeg crashed (SIGSEGV, Segmentation fault) while coding an image"),
        ("kill -ABRT $$", "ffmpeg crashed (SIGABRT, Aborted) while coding an image"),
        ("kill -KILL $$", "ffmpeg was killed (SIGKILL) while coding an image, as when memory"),
        ("kill -TERM $$", "ffmpeg was stopped by SIGTERM while coding an image"),
    ],
)
def test_a_signal_is_a_crash_named_with_its_command(
    tmp_path: Path, run: str, how: str, said: str
) -> None:
    command = [str(ending_with(tmp_path, how)), "-i", "pipe:0", "out file.mkv"]
    with pytest.raises(InternalError) as raised:
        RUNS[run](command)
    message = str(raised.value)
    assert said in message and "no message" not in message
    # (the piped run adds its pipes' names)
    assert raised.value.command[:4] == (command[0], "-i", "pipe:0", "out file.mkv")


@pytest.mark.parametrize("run", list(RUNS))
@pytest.mark.parametrize(
    ("said", "kind"),
    [
        ("[out#0/mov @ 0x1] Error writing trailer: No space left on device", OutputError),
        ("Error opening output x.mkv: Permission denied", OutputError),
        ("Error sending frames to consumers: Cannot allocate memory", OutputError),
        ("Unrecognized option 'dec'.", OutputError),  # an older ffmpeg, named by the user
        ("Unknown encoder 'prores_ks'", OutputError),
        ("[h264 @ 0x1] Invalid NAL unit size (1234 > 56).", InternalError),
        ("[dnxhd @ 0x1] video parameters incompatible with DNxHR", InternalError),
    ],
)
def test_a_refusal_is_the_users_to_fix_only_where_it_names_the_system_or_the_build(
    tmp_path: Path, run: str, said: str, kind: type[Exception]
) -> None:
    """What ffmpeg is given is this program's, so its refusal is a fault to report, with the
    command; a full disk, a permission, memory or an ffmpeg build lacking an option is not."""
    command = [str(ending_with(tmp_path, f'echo "{said}" >&2; exit 1')), "-i", "pipe:0"]
    with pytest.raises((OutputError, InternalError)) as raised:
        RUNS[run](command)
    assert type(raised.value) is kind
    assert str(raised.value).endswith(
        f"ffmpeg failed while coding an image: {said.split('] ')[-1]}"
    )
    if kind is InternalError:
        assert raised.value.command[: len(command)] == tuple(command)


@pytest.mark.parametrize("run", list(RUNS))
def test_an_exit_without_a_word_says_its_status(tmp_path: Path, run: str) -> None:
    command = [str(ending_with(tmp_path, "exit 3"))]
    with pytest.raises(InternalError, match=r"ffmpeg failed while coding an image: exit status 3,"):
        RUNS[run](command)


def test_the_reason_is_the_line_that_says_why_not_what_followed() -> None:
    """An encoder ffmpeg cannot open: its own complaint, not "Nothing was written"."""
    command = [ffmpeg_exe(), "-hide_banner", "-loglevel", "error", "-f", "lavfi"]
    command += ["-i", "color=gray:s=64x64", "-frames:v", "1", "-c:v", "ffv1", "-level", "3"]
    command += ["-slices", "5", "-f", "matroska", "pipe:1"]  # 5 slices: no grid makes them
    with pytest.raises(InternalError) as raised:  # this program asked for them: its fault
        run_ffmpeg(command, None, "coding an image")
    assert str(raised.value).startswith(
        "ffmpeg failed while coding an image: Unsupported number 5 of slices requested"
    )


def test_the_reason_leaves_out_the_source_and_falls_back_to_the_first_line() -> None:
    said = b"[enc:x @ 0x1] Error while opening encoder - maybe\n[out#0 @ 0x2] Conversion failed!\n"
    assert ffmpeg_reason(said, 1) == "Error while opening encoder - maybe"
    said = b"[vf#0:0 @ 0x3] Error sending frames to consumers: Cannot allocate memory\n" + said
    assert ffmpeg_reason(said, 1) == "Error sending frames to consumers: Cannot allocate memory"


def crashing_when_coding(folder: Path) -> Path:
    """The real ffmpeg, but one that crashes (SIGSEGV) when asked to code a picture, as the
    bundled one did with DNxHR at widths that are not whole macroblocks."""
    script = folder / "ffmpeg"
    script.write_text(
        "#!/bin/sh\n"
        'case " $* " in *" -frames:v 1 "*) cat > /dev/null; kill -SEGV $$;; esac\n'
        f'exec "{ffmpeg_exe()}" "$@"\n'
    )
    script.chmod(0o755)
    return script


def test_a_crash_of_ffmpeg_is_an_internal_error_with_its_traceback_and_nothing_written(
    run_cli,  # type: ignore[no-untyped-def]
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(crashing_when_coding(tmp_path)))
    out = tmp_path / "out" / "edit.mov"
    out.parent.mkdir()
    args = ["render", "--text", "hi", "--size", "320x240", "--square", "20", "--blur", "13"]
    status, _, err = run_cli(*args, "--fps", "2", "--bias-seconds", "1", "-o", out)
    assert status == 1  # not the 2 of bad input
    lines = err.splitlines()
    assert lines[0] == "Traceback (most recent call last):"
    assert "in encode_still" in err  # where it failed, for the report
    error, command, request = lines[-3:]
    assert error == (
        f"afterimage-video: internal error: {out}: ffmpeg crashed (SIGSEGV, Segmentation fault)"
        " while coding an image"
    )
    assert command.startswith("afterimage-video: the command was: ")
    assert " -c:v prores_ks " in command
    assert request == (
        "afterimage-video: this is a fault of afterimage-video or of the ffmpeg it runs, not of"
        " the input; please report it with the lines above"
    )
    assert list(out.parent.iterdir()) == []
