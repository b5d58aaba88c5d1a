"""Measure the render against MoviePy, ffmpeg's concat demuxer, Pillow and the code as it
was before the speed work (the baseline), side by side, in one run.

Every number is a whole process, start to exit, the least of --repeats runs
(anything else running on the machine only ever adds time; the medians are
printed too), the commands taken round-robin so that such load falls on all of
them alike, and the disk synced before each, so that none pays for the writing
of the one before. Each ratio is given of the least times and as the median of
the rounds' own ratios: the two commands of a round run moments apart, so that
the second is the better measure where the machine's speed drifts. Measured:

- the 800 x 600 standard sequence (bias 20 s, trigger 5 s, 30 fps, crf 18,
  preset medium) by `afterimage-video render`, by the baseline's render, by
  MoviePy from the same two stills, and by ffmpeg's concat demuxer over the
  same two PNGs;
- `render` of a 3840 x 2160 60 fps sequence of 25 s, by both, and of a
  10-minute loop (the sequence 24 times);
- `presets export` of the shipped presets, 2 jobs, by both (each its own
  presets, those that both ship);
- the standard sequence as a GIF, against Pillow writing the two stills as a
  GIF of two frames;
- the start-up of --help, --version, rules list and presets list;
- the peak memory of the 10-minute 4K render: the largest single process
  (getrusage) and the whole process tree's sum (sampled from /proc).

Each video's frame count is checked by decoding, so the outputs compared are the
same sequence. Run with bench/run.sh, which checks the baseline out.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Sequence
from pathlib import Path

import imageio_ffmpeg
from PIL import Image

HERE = Path(__file__).resolve().parent
BIN = Path(sys.executable).parent
FFMPEG = imageio_ffmpeg.get_ffmpeg_exe()
SIZE_4K = ["--size", "3840x2160", "--fps", "60"]


def timed(command: Sequence[str], env: dict[str, str] | None = None) -> float:
    # The last command's files are written out first: the kernel flushing a 4K clip in the
    # background would otherwise slow whatever runs next, short commands most.
    os.sync()
    start = time.perf_counter()
    subprocess.run(list(command), check=True, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


def frame_count(path: Path) -> int:
    command = [FFMPEG, "-hide_banner", "-loglevel", "error", "-i", str(path)]
    command += ["-map", "0:v", "-c", "copy", "-f", "framecrc", "-"]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return sum(1 for line in out.splitlines() if line and not line.startswith("#"))


def gif_frames(path: Path) -> int:
    with Image.open(path) as image:
        return int(getattr(image, "n_frames", 1))


def tree_rss_kib(pid: int) -> int:
    """Resident memory of a process and all its descendants, from /proc."""
    total = 0
    pending = [pid]
    while pending:
        current = pending.pop()
        try:
            status = Path(f"/proc/{current}/status").read_text()
            children = Path(f"/proc/{current}/task/{current}/children").read_text()
        except OSError:
            continue
        for line in status.splitlines():
            if line.startswith("VmRSS:"):
                total += int(line.split()[1])
        pending.extend(int(child) for child in children.split())
    return total


def peak_memory(command: Sequence[str]) -> tuple[float, float]:
    """(largest single process, largest sampled tree sum) in MB, for one run."""
    wrapper = (
        "import resource, subprocess, sys;"
        "subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL);"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    process = subprocess.Popen(
        [sys.executable, "-c", wrapper, *command], stdout=subprocess.PIPE, text=True
    )
    peak_sum = 0
    stop = threading.Event()

    def sample() -> None:
        nonlocal peak_sum
        while not stop.is_set():
            peak_sum = max(peak_sum, tree_rss_kib(process.pid))
            time.sleep(0.005)

    sampler = threading.Thread(target=sample)
    sampler.start()
    out, _ = process.communicate()
    stop.set()
    sampler.join()
    if process.returncode != 0:
        raise SystemExit(f"bench: {' '.join(command)} failed")
    largest = int(out.strip().splitlines()[-1])
    return largest / 1024, peak_sum / 1024


def concat_list(folder: Path) -> Path:
    # The demuxer ignores the last duration unless the last file is listed again.
    listing = folder / "list.txt"
    bias, trigger = folder / "bias.png", folder / "trigger-1.png"
    listing.write_text(
        f"file '{bias}'\nduration 20\nfile '{trigger}'\nduration 5\nfile '{trigger}'\n"
    )
    return listing


def machine() -> str:
    model = "unknown CPU"
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            model = line.split(":", 1)[1].strip()
            break
    memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"{model}, {os.cpu_count()} cores, {memory:.0f} GiB, {platform.platform()}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--font", help="a font for the word (default: the grid font)")
    parser.add_argument("--old", type=Path, required=True, help="the baseline's source tree")
    parser.add_argument("--baseline", default="the baseline", help="its commit, for the report")
    parser.add_argument(
        "--moviepy-python",
        default=sys.executable,
        help="the Python that has MoviePy (bench/run.sh: bench/moviepy/.venv, locked apart)",
    )
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="afterimage-bench-"))
    try:
        run_bench(work, args)
    finally:
        shutil.rmtree(work)


def run_bench(work: Path, args: argparse.Namespace) -> None:
    program = [sys.executable, "-m", "afterimage_video"]
    word = ["--text", "hello", "--rules", "f6"] + (["--font", args.font] if args.font else [])
    render = [*program, "render", *word]
    # The baseline runs from its own tree, found first on the path (its packaged fonts and
    # presets come from the installed package: the same grid font).
    old_env = {**os.environ, "PYTHONPATH": str(args.old)}
    stills = work / "stills"
    subprocess.run([*render, "--stills", str(stills)], check=True)
    videos = ["render", "render-old", "moviepy", "concat", "4k-25s", "4k-25s-old", "4k-10min"]
    out = {name: work / f"{name}.mp4" for name in videos}
    out |= {"gif": work / "render.gif", "pillow-gif": work / "pillow.gif"}
    baseline = [args.moviepy_python, str(HERE / "moviepy_baseline.py")]
    baseline += [str(stills / "bias.png"), str(stills / "trigger-1.png")]
    pillow = [sys.executable, str(HERE / "pillow_gif_baseline.py")]
    pillow += [str(stills / "bias.png"), str(stills / "trigger-1.png")]
    concat = [FFMPEG, "-hide_banner", "-loglevel", "error", "-y", "-f", "concat", "-safe", "0"]
    # fps=30 and -t 25 give exactly the 600 + 150 frames (checked below).
    concat += ["-i", str(concat_list(stills)), "-vf", "fps=30", "-t", "25"]
    concat += ["-c:v", "libx264", "-preset", "medium", "-crf", "18", "-pix_fmt", "yuv420p"]
    old_presets = sorted(str(path) for path in (args.old / "presets").glob("*.toml"))
    # The presets both trees ship, so that the two exports do the same work (presets added
    # since the baseline are left out of both).
    ours = HERE.parent / "presets"
    new_presets = [str(ours / Path(path).name) for path in old_presets]
    new_presets = [path for path in new_presets if Path(path).exists()]
    old_presets = [path for path in old_presets if (ours / Path(path).name).exists()]
    export = [*program, "presets", "export", "--jobs", "2", "--force"]
    new: dict[str, list[str]] = {
        "moviepy": [*baseline, str(out["moviepy"])],
        "concat": [*concat, str(out["concat"])],
        "render": [*render, "-o", str(out["render"])],
        "4k-25s": [*render, *SIZE_4K, "-o", str(out["4k-25s"])],
        "4k-10min": [*render, *SIZE_4K, "--loop", "24", "-o", str(out["4k-10min"])],
        "export": [*export, *new_presets, "--out", str(work / "export")],
        "gif": [*render, "-o", str(out["gif"])],
        "pillow-gif": [*pillow, str(out["pillow-gif"])],
        "help": [str(BIN / "afterimage-video"), "--help"],
        "version": [str(BIN / "afterimage-video"), "--version"],
        "rules list": [str(BIN / "afterimage-video"), "rules", "list"],
        "presets list": [str(BIN / "afterimage-video"), "presets", "list"],
    }
    old: dict[str, list[str]] = {
        "render-old": [*render, "-o", str(out["render-old"])],
        "4k-25s-old": [*render, *SIZE_4K, "-o", str(out["4k-25s-old"])],
        "export-old": [*export, *old_presets, "--out", str(work / "export-old")],
    }
    runs: dict[str, list[float]] = {name: [] for name in [*new, *old]}
    load_before = os.getloadavg()
    for _ in range(args.repeats):
        for name, command in new.items():
            runs[name].append(timed(command))
        for name, command in old.items():
            runs[name].append(timed(command, old_env))
    load_after = os.getloadavg()
    frames = {name: frame_count(out[name]) for name in videos}
    frames |= {name: gif_frames(out[name]) for name in ("gif", "pillow-gif")}
    exported = {name: len(list((work / name).glob("*.json"))) for name in ("export", "export-old")}
    largest, tree = peak_memory(new["4k-10min"])
    print(f"\nmachine: {machine()}")
    print(f"baseline: {args.baseline}; load average before {load_before[0]:.1f}, after")
    print(f"{load_after[0]:.1f}; whole-process wall time, least of {args.repeats} runs\n")
    report(runs, frames, exported)
    print("\n| peak memory, 4K 10-min render (target < 600 MB) | MB |")
    print("|---|---:|")
    print(f"| largest single process (getrusage) | {largest:.0f} |")
    print(f"| whole process tree, sampled sum | {tree:.0f} |")


def paired(runs: dict[str, list[float]], top: str, bottom: str) -> float:
    """The median of the rounds' own ratios: the two commands of a round ran moments apart,
    so a machine whose speed drifts (this one's does, by 40% within an hour) slows both."""
    return statistics.median(a / b for a, b in zip(runs[top], runs[bottom], strict=True))


def report(
    runs: dict[str, list[float]],
    frames: dict[str, int],
    exported: dict[str, int],
) -> None:
    times = {name: min(values) for name, values in runs.items()}
    medians = {name: statistics.median(values) for name, values in runs.items()}
    rows = [
        ("MoviePy 2.2.1, 800x600, 25 s", "moviepy", frames["moviepy"]),
        ("ffmpeg concat demuxer over 2 PNGs", "concat", frames["concat"]),
        ("afterimage-video render, 800x600, 25 s", "render", frames["render"]),
        ("baseline render, 800x600, 25 s", "render-old", frames["render-old"]),
        ("render, 3840x2160 60 fps, 25 s", "4k-25s", frames["4k-25s"]),
        ("baseline render, 3840x2160 60 fps, 25 s", "4k-25s-old", frames["4k-25s-old"]),
        ("render, 3840x2160 60 fps, 10 min", "4k-10min", frames["4k-10min"]),
        ("presets export, 2 jobs", "export", exported["export"]),
        ("baseline presets export, 2 jobs", "export-old", exported["export-old"]),
        ("render -o hello.gif, 800x600", "gif", frames["gif"]),
        ("Pillow writing the two stills as a GIF", "pillow-gif", frames["pillow-gif"]),
    ]
    print("| what | seconds | median | frames (presets) |")
    print("|---|---:|---:|---:|")
    for label, name, count in rows:
        print(f"| {label} | {times[name]:.2f} | {medians[name]:.2f} | {count} |")
    print("\n| start-up (target < 0.15 s) | seconds | median |")
    print("|---|---:|---:|")
    for name in ("help", "version", "rules list", "presets list"):
        print(f"| {name} | {times[name]:.3f} | {medians[name]:.3f} |")
    pairs = [
        ("MoviePy / render (target >= 10)", "moviepy", "render"),
        ("concat demuxer / render (target >= 6)", "concat", "render"),
        ("baseline / render, 800x600", "render-old", "render"),
        ("4K 25 s render / baseline's (target <= 0.5)", "4k-25s", "4k-25s-old"),
        ("4K 10 min / 4K 25 s", "4k-10min", "4k-25s"),
        ("presets export / baseline's", "export", "export-old"),
        ("GIF render / Pillow's two frames (target <= 1.5)", "gif", "pillow-gif"),
    ]
    print("\n| ratio | of the least times | median of the rounds' ratios |")
    print("|---|---:|---:|")
    for label, top, bottom in pairs:
        least = times[top] / times[bottom]
        print(f"| {label} | {least:.2f} | {paired(runs, top, bottom):.2f} |")
    seconds = f"{times['export']:.2f} | {medians['export']:.2f} (median)"
    print(f"| presets export, seconds (target <= 3) | {seconds} |")


if __name__ == "__main__":
    main()
