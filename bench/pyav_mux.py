"""Would PyAV serve the muxing better? Our coded frames into MP4 and MOV in process, timed by
the package's own rule, against the ffmpeg process fed through a pipe that the writers run now
(issue 23, item 7).

The package codes every distinct image once and hands ffmpeg the stream of the
whole timeline: Annex B H.264 on stdin for an MP4 (muxed with ffmpeg's setts
filter and, in the same run, the copies' check decoded), a Matroska stream of the
intra frames (output/container/ebml.py) for a MOV or MKV. This script codes a
sequence once with the package (its writer caught at the moment it would mux),
then muxes the same coded frames both ways, each in a fresh process:

- ffmpeg: the package's own mux (output/writers/mp4.mux_mp4, intra.mux);
- pyav: PyAV (FFmpeg's libraries, bound for Python), in process: every access
  unit or frame a packet with its timestamps by container.mux's rule (frame N at
  N / fps, to the nearest tick), the copies' check decoded in process as well
  (H.264) and compared as arrays.

For each case it prints the mux's wall time (the whole process and the mux call
alone, the least of --repeats rounds, the two ways taken in turn) and peak memory
(the Python process, and the ffmpeg it ran), and whether the two files decode
frame-identical (framemd5 by Debian's /usr/bin/ffmpeg) and hold the same packets
(pts, dts, duration, keyframe flag: Debian's ffprobe).

Run by hand, with a Python that has the package and PyAV (`av`, not a dependency
of the package; see docs/bench.md): python bench/pyav_mux.py [--repeats N]
"""

from __future__ import annotations

import argparse
import io
import json
import pickle
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

FFMPEG, FFPROBE = "/usr/bin/ffmpeg", "/usr/bin/ffprobe"
KEEP = None if "--keep" not in sys.argv else Path(sys.argv[sys.argv.index("--keep") + 1])
CASES = {
    # name: (render's arguments, output suffix)
    "mp4-800x600-25s": (["--text", "hello", "--rules", "f6"], ".mp4"),
    "mp4-4k60-10min": (
        ["--text", "hello", "--rules", "f6", "--size", "3840x2160", "--fps", "60", "--loop", "24"],
        ".mp4",
    ),
    "prores-1080p-25s": (["--text", "hello", "--rules", "f6", "--size", "1920x1080"], ".mov"),
    "ffv1-1080p-25s": (["--text", "hello", "--rules", "f6", "--size", "1920x1080"], ".mkv"),
}


def coded(case: str, folder: Path) -> Path:
    """The case coded by the package, caught where its writer would mux; pickled."""
    from afterimage_video.cli.main import main
    from afterimage_video.output.writers import intra, mp4

    arguments, suffix = CASES[case]
    caught: list[Any] = []
    own_mp4, own_intra = mp4.mux_mp4, intra.mux

    def catch_mp4(path: Path, video: Any) -> None:
        caught.append(video)
        own_mp4(path, video)

    def catch_intra(path: Path, video: Any) -> None:
        caught.append(video)
        own_intra(path, video)

    mp4.mux_mp4, intra.mux = catch_mp4, catch_intra  # type: ignore[assignment]
    try:
        status = main(["render", *arguments, "-o", str(folder / f"{case}-render{suffix}")])
    finally:
        mp4.mux_mp4, intra.mux = own_mp4, own_intra  # type: ignore[assignment]
    assert status == 0 and len(caught) == 1, (status, caught)
    path = folder / f"{case}.pickle"
    path.write_bytes(pickle.dumps(caught[0]))
    return path


# --- PyAV -------------------------------------------------------------------------------


def h264_packets(video: Any) -> Iterator[tuple[bytes, bool]]:
    """Each access unit of the stream the package writes (container.mux's pieces), Annex B,
    and whether it is a keyframe: the parameter sets and the first IDR are the first."""
    from afterimage_video.output.codec.nal import annex_b, split_nal_units
    from afterimage_video.output.codec.still import keyframe_interval, stream_pieces

    longest = keyframe_interval(video.options.keyframe_seconds, video.timeline.fps)
    streams = {name: still.stream for name, still in video.stills.items()}
    pieces = stream_pieces(streams, video.timeline, longest)
    header = next(pieces)
    split: dict[int, list[bytes]] = {}  # a chunk reused is the same bytes object: split once
    for chunk in pieces:
        if id(chunk) not in split:
            split[id(chunk)] = [annex_b([unit]) for unit in split_nal_units(chunk)]
        units = split[id(chunk)]
        yield header + units[0], True  # a chunk is one IDR picture, then its copies
        header = b""
        for unit in units[1:]:
            yield unit, False


def checked_in_process(video: Any) -> None:
    """The package's check that the copies decode exact, by PyAV's decoder: every image's
    check frames decoded (strictly), and each image's frames one picture."""
    import av
    import numpy as np

    from afterimage_video.output.codec.still import CHECK_FRAMES, check_stream

    streams = [still.stream for still in video.stills.values()]
    decoder = av.CodecContext.create("h264", "r")
    decoder.options = {"err_detect": "explode"}
    data = check_stream(streams)
    decoded, first = 0, None
    for packet in [*decoder.parse(data), *decoder.parse(None), None]:
        for frame in decoder.decode(packet):
            picture = frame.to_ndarray()
            if decoded % CHECK_FRAMES == 0:
                first = picture  # the image's keyframe: its copies must equal it
            elif not np.array_equal(picture, first):
                raise SystemExit("a copy is not exact")
            decoded += 1
    if decoded != len(streams) * CHECK_FRAMES:
        raise SystemExit(f"the check decoded {decoded} frames")


def pyav_mux(path: Path, video: Any) -> None:
    import av

    from afterimage_video.output.container import ebml
    from afterimage_video.output.container.mux import frame_tick
    from afterimage_video.output.container.quicktime import set_vendor
    from afterimage_video.output.timing.framerate import frame_duration_ticks
    from afterimage_video.output.writers.intra import TICK_NS

    fps = video.timeline.fps
    intra = hasattr(video, "profile")
    if intra:
        container = "mov" if video.profile.container == "mov" else "matroska"
        first = next(iter(video.stills.values()))
        # The codec's parameters, as the encoder gave them, read from one frame's Matroska.
        one = ebml.stream_header(first.track_entry, TICK_NS) + b"".join(
            ebml.cluster(0, [first.frame])
        )
        template = av.open(io.BytesIO(one), format="matroska")
        # Matroska keeps a ProRes frame without its first 8 bytes (its size and "icpf"),
        # which its demuxer puts back: a .mov holds the whole frame.
        frames = {name: _whole_frame(still) for name, still in video.stills.items()}
        packets: Iterator[tuple[bytes, bool]] = (
            (frames[segment.image], True)
            for segment in video.timeline.segments
            for _ in range(segment.frame_count)
        )
    else:
        container = "mp4"
        checked_in_process(video)
        packets = h264_packets(video)
        first_unit = next(packets)
        template = av.open(io.BytesIO(first_unit[0]), format="h264")
        packets = _chained(first_unit, packets)
    options = {"fflags": "+bitexact"}
    if container in ("mp4", "mov"):
        timescale, ticks = frame_duration_ticks(fps)
        options |= {"video_track_timescale": str(timescale), "use_editlist": "0"}
    else:
        timescale = 1000  # Matroska's time base: a millisecond
        ticks = 0
    if container == "mp4":
        options["movflags"] = "+faststart"
    with av.open(str(path), "w", format=container, options=options) as out:
        stream = out.add_stream_from_template(template.streams.video[0])
        if intra and video.profile.fourcc is not None:
            stream.codec_tag = video.profile.fourcc.decode("ascii")
        base = Fraction(1, timescale)
        stream.time_base = base
        stream.codec_context.framerate = fps  # Matroska's DefaultDuration, as ffmpeg gives it
        for index, (data, keyframe) in enumerate(packets):
            packet = av.Packet(data)
            packet.stream = stream
            packet.time_base = base
            packet.pts = packet.dts = frame_tick(index, fps, timescale)
            packet.duration = ticks or (frame_tick(index + 1, fps, timescale) - packet.pts)
            packet.is_keyframe = keyframe
            out.mux(packet)
    template.close()
    if intra and video.profile.vendor is not None and video.profile.fourcc is not None:
        set_vendor(path, {video.profile.fourcc}, video.profile.vendor)


def _whole_frame(still: Any) -> bytes:
    if still.codec_id != "V_PRORES":
        return bytes(still.frame)
    return (len(still.frame) + 8).to_bytes(4, "big") + b"icpf" + still.frame


def _chained(first: tuple[bytes, bool], rest: Iterator[tuple[bytes, bool]]) -> Iterator[Any]:
    yield first
    yield from rest


# --- one mux in a fresh process -------------------------------------------------------------


def mux_once(how: str, pickled: Path, out: Path) -> None:
    """Mux the pickled video `how` ("ffmpeg" or "pyav"); print the seconds and peak memory."""
    start = time.perf_counter()
    if how == "pyav":
        import av  # noqa: F401  (its load is part of what a render would pay)
    from afterimage_video.output.writers import intra, mp4

    video = pickle.loads(pickled.read_bytes())
    loaded = time.perf_counter()
    if how == "pyav":
        pyav_mux(out, video)
    elif hasattr(video, "profile"):
        intra.mux(out, video)
    else:
        mp4.mux_mp4(out, video)
    done = time.perf_counter()
    # VmHWM, not getrusage: a process's ru_maxrss starts from its parent's at the fork.
    status = Path("/proc/self/status").read_text().split("VmHWM:")[1].split()[0]
    figures = {"mux": done - loaded, "startup": loaded - start, "own": int(status) / 1024}
    print(json.dumps(figures))


def run_mux(how: str, pickled: Path, out: Path) -> dict[str, float]:
    """One mux in a process of its own: its figures, the whole process's seconds, and the
    peak of the resident memory of it and its ffmpeg together (bench.py's sampling)."""
    from bench import tree_rss_kib

    start = time.perf_counter()
    command = [sys.executable, __file__, "--mux", how, str(pickled), str(out)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    peak = 0
    stop = threading.Event()

    def sample() -> None:
        nonlocal peak
        while not stop.is_set():
            peak = max(peak, tree_rss_kib(process.pid))
            time.sleep(0.005)

    sampler = threading.Thread(target=sample)
    sampler.start()
    out_text, errors = process.communicate()
    stop.set()
    sampler.join()
    if process.returncode != 0:
        raise SystemExit(f"{how} failed:\n{errors}")
    figures: dict[str, float] = json.loads(out_text.splitlines()[-1])
    figures["process"] = time.perf_counter() - start
    figures["tree"] = peak / 1024
    return figures


# Decoding 36,000 4K frames three times would take a quarter of an hour on this machine: there
# the packets are compared, each one's MD5 (the same bytes, times and codec parameters decode
# to the same frames).
PACKETS_ONLY = {"mp4-4k60-10min"}


def framemd5(path: Path, decode: bool = True) -> list[str]:
    command = [FFMPEG, "-nostdin", "-v", "error", "-i", str(path), "-map", "0:v"]
    command += [] if decode else ["-c", "copy"]
    out = subprocess.run([*command, "-f", "framemd5", "-"], capture_output=True, text=True)
    return [line for line in out.stdout.splitlines() if not line.startswith("#")]


def packets(path: Path) -> list[str]:
    command = [FFPROBE, "-v", "error", "-select_streams", "v:0", "-show_entries"]
    command += ["packet=pts,dts,duration,flags", "-of", "csv=p=0", str(path)]
    return subprocess.run(command, capture_output=True, text=True, check=True).stdout.split()


def compare(cases: Sequence[str], repeats: int) -> None:
    import av

    rows = []
    with tempfile.TemporaryDirectory(prefix="afterimage-pyav-") as name:
        folder = Path(name) if KEEP is None else KEEP
        for case in cases:
            pickled = coded(case, folder)
            suffix = CASES[case][1]
            outs = {how: folder / f"{case}-{how}{suffix}" for how in ("ffmpeg", "pyav")}
            runs: dict[str, list[dict[str, float]]] = {"ffmpeg": [], "pyav": []}
            for _ in range(repeats):  # in turn, so that the machine's drift falls on both
                for how in runs:
                    runs[how].append(run_mux(how, pickled, outs[how]))
            decode = case not in PACKETS_ONLY
            decoded = framemd5(outs["pyav"], decode)
            same_frames = framemd5(outs["ffmpeg"], decode) == decoded and bool(decoded)
            listed = packets(outs["pyav"])
            same_packets = packets(outs["ffmpeg"]) == listed
            frames = len(listed)
            rows.append((case, frames, runs, same_frames, same_packets))
    print(f"\nPyAV {av.__version__} (FFmpeg {av.ffmpeg_version_info}), least of {repeats}\n")
    print("| case | frames | how | process s | mux s | median mux s | Python MB | all MB |")
    print("|---|---:|---|---:|---:|---:|---:|---:|")
    for case, frames, runs, _, _ in rows:
        for how, figures in runs.items():
            least = {key: min(f[key] for f in figures) for key in figures[0]}
            median = statistics.median(f["mux"] for f in figures)
            # The sampling may miss a short peak that VmHWM, exact, caught.
            memory = max(f["own"] for f in figures), max(max(f["tree"], f["own"]) for f in figures)
            print(
                f"| {case} | {frames} | {how} | {least['process']:.2f} | {least['mux']:.2f} |"
                f" {median:.2f} | {memory[0]:.0f} | {memory[1]:.0f} |"
            )
    print(f"\nframemd5 of the packets, not decoded: {', '.join(sorted(PACKETS_ONLY))}")
    print("\n| case | pyav / ffmpeg, process | same frames (framemd5) | same packets |")
    print("|---|---:|---|---|")
    for case, _, runs, same_frames, same_packets in rows:
        ratio = statistics.median(
            p["process"] / f["process"] for p, f in zip(runs["pyav"], runs["ffmpeg"], strict=True)
        )
        print(f"| {case} | {ratio:.2f} | {same_frames} | {same_packets} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--case", action="append", choices=sorted(CASES))
    parser.add_argument("--keep", type=Path, help="a folder to keep the files in")
    parser.add_argument("--mux", nargs=3, metavar=("HOW", "PICKLE", "OUT"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.mux:
        mux_once(args.mux[0], Path(args.mux[1]), Path(args.mux[2]))
    else:
        compare(args.case or list(CASES), args.repeats)


if __name__ == "__main__":
    main()
