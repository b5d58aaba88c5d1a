"""Measure the render against MoviePy and ffmpeg's concat demuxer, side by side, in one run.

Every number is a whole process, start to exit, median of --repeats runs:

- the 800 x 600 standard sequence (bias 20 s, trigger 5 s, 30 fps, crf 18,
  preset medium) by `afterimage-video render`, by MoviePy from the same two
  stills, and by ffmpeg's concat demuxer over the same two PNGs;
- `render` of a 25 s and of a 10-minute (the sequence 24 times) 3840 x 2160
  60 fps loop;
- the peak memory of the 10-minute 4K render: the largest single process
  (getrusage) and the whole process tree's sum (sampled from /proc).

Each output's frame count is checked by decoding, so the three 800 x 600
outputs are the same sequence. Run with bench/run.sh.
"""

from __future__ import annotations

import argparse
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

HERE = Path(__file__).resolve().parent
BIN = Path(sys.executable).parent
FFMPEG = imageio_ffmpeg.get_ffmpeg_exe()


def timed(command: Sequence[str]) -> float:
    start = time.perf_counter()
    subprocess.run(list(command), check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def frame_count(path: Path) -> int:
    command = [FFMPEG, "-hide_banner", "-loglevel", "error", "-i", str(path)]
    command += ["-map", "0:v", "-c", "copy", "-f", "framecrc", "-"]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return sum(1 for line in out.splitlines() if line and not line.startswith("#"))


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--font", help="a font for the word (default: the grid font)")
    args = parser.parse_args()
    render = [str(BIN / "afterimage-video"), "render", "--text", "hello", "--rules", "f6"]
    if args.font:
        render += ["--font", args.font]
    work = Path(tempfile.mkdtemp(prefix="afterimage-bench-"))
    try:
        run_bench(work, render, args.repeats)
    finally:
        shutil.rmtree(work)


def run_bench(work: Path, render: list[str], repeats: int) -> None:
    stills = work / "stills"
    subprocess.run([*render, "--stills", str(stills)], check=True)
    outputs = {name: work / f"{name}.mp4" for name in ("render", "moviepy", "concat")}
    outputs |= {"4k-25s": work / "4k-25s.mp4", "4k-10min": work / "4k-10min.mp4"}
    baseline = [sys.executable, str(HERE / "moviepy_baseline.py")]
    baseline += [str(stills / "bias.png"), str(stills / "trigger-1.png")]
    concat = [FFMPEG, "-hide_banner", "-loglevel", "error", "-y", "-f", "concat", "-safe", "0"]
    # fps=30 and -t 25 give exactly the 600 + 150 frames (checked below).
    concat += ["-i", str(concat_list(stills)), "-vf", "fps=30", "-t", "25"]
    concat += ["-c:v", "libx264", "-preset", "medium", "-crf", "18", "-pix_fmt", "yuv420p"]
    big = [*render, "--size", "3840x2160", "--fps", "60"]
    commands = {
        "moviepy": [*baseline, str(outputs["moviepy"])],
        "concat": [*concat, str(outputs["concat"])],
        "render": [*render, "-o", str(outputs["render"])],
        "4k-25s": [*big, "-o", str(outputs["4k-25s"])],
        "4k-10min": [*big, "--loop", "24", "-o", str(outputs["4k-10min"])],
    }
    # Round-robin, so that load from anything else on the machine falls on all alike.
    runs: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeats):
        for name, command in commands.items():
            runs[name].append(timed(command))
    times = {name: statistics.median(values) for name, values in runs.items()}
    frames = {name: frame_count(path) for name, path in outputs.items()}
    largest, tree = peak_memory(commands["4k-10min"])
    report(times, frames, largest, tree, repeats)


def report(
    times: dict[str, float], frames: dict[str, int], largest: float, tree: float, repeats: int
) -> None:
    rows = [
        ("MoviePy 2.2.1, 800x600, 25 s", times["moviepy"], frames["moviepy"]),
        ("ffmpeg concat demuxer over 2 PNGs", times["concat"], frames["concat"]),
        ("afterimage-video render, 800x600, 25 s", times["render"], frames["render"]),
        ("afterimage-video render, 3840x2160 60 fps, 25 s", times["4k-25s"], frames["4k-25s"]),
        (
            "afterimage-video render, 3840x2160 60 fps, 10 min",
            times["4k-10min"],
            frames["4k-10min"],
        ),
    ]
    print(f"\nwhole-process wall time, median of {repeats} runs\n")
    print("| what | seconds | frames |")
    print("|---|---:|---:|")
    for name, seconds, count in rows:
        print(f"| {name} | {seconds:.2f} | {count} |")
    ratios = [
        ("MoviePy / render (target >= 5)", times["moviepy"] / times["render"]),
        ("concat demuxer / render (target >= 3)", times["concat"] / times["render"]),
        ("4K 10 min / 4K 25 s (target <= 2)", times["4k-10min"] / times["4k-25s"]),
    ]
    print("\n| ratio | measured |")
    print("|---|---:|")
    for name, value in ratios:
        print(f"| {name} | {value:.1f} |")
    print("\n| peak memory, 4K 10-min render (target < 600 MB) | MB |")
    print("|---|---:|")
    print(f"| largest single process (getrusage) | {largest:.0f} |")
    print(f"| whole process tree, sampled sum | {tree:.0f} |")


if __name__ == "__main__":
    main()
