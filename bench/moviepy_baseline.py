"""The MoviePy way to the standard sequence: two image clips, concatenated, written at 30 fps."""

from __future__ import annotations

import sys

from moviepy import ImageClip, concatenate_videoclips


def main() -> None:
    bias, trigger, output = sys.argv[1:4]
    clips = [ImageClip(bias).with_duration(20), ImageClip(trigger).with_duration(5)]
    video = concatenate_videoclips(clips)
    video.write_videofile(
        output,
        fps=30,
        codec="libx264",
        preset="medium",
        ffmpeg_params=["-crf", "18", "-pix_fmt", "yuv420p"],
        audio=False,
        logger=None,
    )


if __name__ == "__main__":
    main()
