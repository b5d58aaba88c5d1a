"""A render into a --stills folder that an earlier render used leaves only its own stills."""

from __future__ import annotations

from pathlib import Path

from PIL import Image


def test_a_second_render_removes_the_earlier_ones_numbered_stills_only(
    tmp_path: Path, run_cli
) -> None:  # type: ignore[no-untyped-def]
    stills = tmp_path / "stills"
    two = ("--pattern", "checkerboard:2", "--pattern", "stripes:3")
    status, _, err = run_cli(
        "render", *two, "--size", "64x48", "--square", "8", "--blur", "1", "--stills", stills
    )
    assert status == 0, err
    assert sorted(p.name for p in stills.iterdir()) == [
        "bias.png",
        "target-1.png",
        "target-2.png",
        "trigger-1.png",
        "trigger-2.png",
    ]
    # Files of the user's own, even ones that look alike, are left alone.
    keep = ["notes.txt", "trigger-02.png", "trigger-2.png.bak", "target-x.png"]
    for name in keep:
        (stills / name).write_text("mine", encoding="utf-8")
    one = ("--pattern", "stripes:2", "--size", "64x48", "--square", "8", "--blur", "1")
    status, _, err = run_cli("render", *one, "--stills", stills)
    assert status == 0, err
    assert sorted(p.name for p in stills.iterdir()) == sorted(
        ["bias.png", "target-1.png", "trigger-1.png", *keep]
    )
    assert f"note: {stills}: removed target-2.png, trigger-2.png, left by an earlier render" in err
    with Image.open(stills / "target-1.png") as target:
        assert target.size == (64, 48)


def test_a_failed_render_removes_nothing(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    stills = tmp_path / "stills"
    stills.mkdir()
    (stills / "trigger-2.png").write_bytes(b"earlier")
    status, _, _ = run_cli("render", "--svg", tmp_path / "missing.svg", "--stills", stills)
    assert status == 2
    assert (stills / "trigger-2.png").read_bytes() == b"earlier"
