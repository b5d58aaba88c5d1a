"""One self-contained HTML file from a page template of this package and its data.

The pages are real files here (``player.html``, ``engine.js``, ``page.css``, ...):
a template names its styles and scripts as ``<link rel="stylesheet" href=...>``
and ``<script src=...></script>``, so that it opens as it is while being worked
on, and the writer puts each file's text in their place. The data (images as
PNG data URIs, segments, texts) goes into the page's
``<script type="application/json" id="afterimage-data">``. Nothing is left to
fetch: the page works opened from disk or from any static server.
"""

from __future__ import annotations

import base64
import json
import re
from collections.abc import Mapping
from importlib import resources
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB
from afterimage_video.output.writers.stills import png_bytes

_STYLE = re.compile(r'<link rel="stylesheet" href="([\w.-]+)" />')
# A script may be in a folder of its own (vendor/three.min.js: npm code, built, not ours).
_SCRIPT = re.compile(r'<script src="((?:[\w-]+/)?[\w.-]+)"></script>')
_DATA = '<script type="application/json" id="afterimage-data">{}</script>'


def page_file(name: str) -> str:
    """The text of one of the package's page files."""
    return resources.files("afterimage_video.web").joinpath(name).read_text(encoding="utf-8")


def _inline(name: str, tag: str) -> str:
    text = page_file(name)
    # Inside <style> or <script> only the closing tag could end the element early.
    if f"</{tag}" in text.lower():
        message = f"page file {name} contains '</{tag}', which would end its element"
        raise ValueError(message)
    return f"<{tag}>\n{text}</{tag}>"


def data_json(data: Mapping[str, Any]) -> str:
    """JSON safe inside a <script> element: '</' and '<!--' cannot occur in it."""
    text = json.dumps(data, separators=(",", ":"), ensure_ascii=True)
    return text.replace("<", "\\u003c")


def page_html(template: str, data: Mapping[str, Any]) -> str:
    """The template with its styles, scripts and data in place."""
    html = page_file(template)
    if _DATA not in html:
        message = f"page template {template} has no afterimage-data element"
        raise ValueError(message)
    html = _STYLE.sub(lambda found: _inline(found.group(1), "style"), html)
    html = _SCRIPT.sub(lambda found: _inline(found.group(1), "script"), html)
    filled = _DATA.replace("{}", data_json(data))
    return html.replace(_DATA, filled)


def png_data_uri(image: RGB) -> str:
    """An 8-bit RGB image as a PNG data URI, the bytes of the stills, which a browser
    takes as sRGB and draws unchanged."""
    return "data:image/png;base64," + base64.b64encode(png_bytes(image)).decode("ascii")


def colour_hex(*images: RGB) -> str:
    """The mean colour of images, channel by channel, as a CSS colour: a colour sequence's
    surround, for each cone class's mean adaptation is its own channel's mean."""
    means = np.mean([np.asarray(image, dtype=np.float64).mean(axis=(0, 1)) for image in images], 0)
    red, green, blue = (int(np.floor(value + 0.5)) for value in means)
    return f"#{red:02x}{green:02x}{blue:02x}"


def surround_hex(in_colour: bool, *images: RGB) -> str:
    """The surround that adds no new afterimage after `images`: their mean, channel by
    channel in colour (each cone class adapts to its own mean), else their mean grey."""
    return (colour_hex if in_colour else grey_hex)(*images)


def grey_hex(*images: RGB) -> str:
    """The mean grey of images (each weighing the same) as a CSS colour: the surround
    that adds no new afterimage after them (the mean adaptation they leave is that grey)."""
    mean = float(np.mean([np.asarray(image, dtype=np.float64).mean() for image in images]))
    level = int(np.floor(mean + 0.5))
    return f"#{level:02x}{level:02x}{level:02x}"
