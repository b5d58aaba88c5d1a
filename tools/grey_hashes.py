"""The SHA-256 of every shipped preset's stills and manifest, as JSON on stdout.

tests/golden/grey-presets.json holds this table as main made it before colour
renders existed (run with the package of that commit first on the path); the
test tests/rendering/test_grey_unchanged.py renders the presets again and holds
every grey still and manifest to it, byte for byte.

    mkdir /tmp/main-tree && git -C /work/main archive main | tar -x -C /tmp/main-tree
    ln -s ../fonts /tmp/main-tree/afterimage_video/fonts
    ln -s ../presets /tmp/main-tree/afterimage_video/shipped_presets
    cd /tmp && PYTHONPATH=/tmp/main-tree $TREE/.venv/bin/python $TREE/tools/grey_hashes.py \
        /tmp/main-tree/presets > grey-presets-main.json

($TREE is this work tree; run from outside it, so that the package first on the path is
main's; the two links stand for pyproject.toml's package-dir, which maps fonts/ and presets/
into the package of an install; the folder of presets given is main's too, default the
packaged ones).
"""

from __future__ import annotations

import hashlib
import io
import json
import sys
from pathlib import Path

from PIL import Image

from afterimage_video.output.timing.timeline import plan
from afterimage_video.output.writers.manifest import sequence_manifest, to_json
from afterimage_video.rendering.pipeline import render
from afterimage_video.sequences.catalogue import packaged_presets_dir, preset_files
from afterimage_video.sequences.options import render_settings, video_request
from afterimage_video.sequences.presets import load_preset


def png_digest(image: object) -> str:
    """The digest of the PNG the stills writer would write: Pillow, no options."""
    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")  # type: ignore[arg-type]
    return hashlib.sha256(buffer.getvalue()).hexdigest()


def preset_hashes(folder: Path | None = None) -> dict[str, dict[str, str]]:
    table: dict[str, dict[str, str]] = {}
    for path in preset_files(folder or packaged_presets_dir()):
        options = load_preset(path).options
        rendered = render(render_settings(options))
        timing = video_request(options, None, None).timing
        timeline = plan(timing, len(rendered.trigger_images)).timeline
        document = sequence_manifest(rendered, timeline)
        document.pop("version")
        entry = {
            name: hashlib.sha256(image.tobytes()).hexdigest()
            for name, image in rendered.stills().items()
        }
        entry["manifest"] = hashlib.sha256(to_json(document).encode()).hexdigest()
        table[path.stem] = entry
    return table


if __name__ == "__main__":
    given = Path(sys.argv[1]) if len(sys.argv) > 1 else None
    json.dump(preset_hashes(given), sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")
