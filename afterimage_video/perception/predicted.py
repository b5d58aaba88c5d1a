"""The predicted afterimage and the audit of any render, grey or colour: one entry for the
writers and the command line, which need not know which a render is."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

from afterimage_video.arrays import RGB
from afterimage_video.perception.audit import Audit, audit_rendered
from afterimage_video.perception.colour import (
    ColourAudit,
    audit_colour,
    colour_previews,
    colour_seen_frames,
)
from afterimage_video.perception.model import ModelParams
from afterimage_video.perception.previews import OnScreen, Seconds, previews, seen_frames
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.rendering.viewing import Viewing


def predicted_previews(
    rendered: Rendered,
    seconds: Seconds,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
) -> tuple[RGB, ...]:
    """The predicted afterimage at each trigger's onset (perception.previews; in colour,
    perception.colour)."""
    if rendered.settings.colour is not None:
        return colour_previews(rendered, seconds, params, viewing)
    return previews(rendered, seconds, params, viewing)


def predicted_seen(
    rendered: Rendered,
    screens: Sequence[OnScreen],
    fps: float,
    viewing: Viewing | None = None,
) -> Iterator[RGB]:
    """What the viewer is predicted to see, frame by frame (perception.previews.seen_frames;
    in colour, channel by channel)."""
    if rendered.settings.colour is not None:
        return colour_seen_frames(rendered, screens, fps, viewing=viewing)
    return seen_frames(rendered, screens, fps, viewing=viewing)


def audit_any(
    rendered: Rendered, seconds: Seconds, viewing: Viewing | None = None, ocr: bool = True
) -> Audit | ColourAudit:
    if rendered.settings.colour is not None:
        return audit_colour(rendered, seconds, viewing=viewing, ocr=ocr)
    return audit_rendered(rendered, seconds, viewing=viewing, ocr=ocr)


def audit_outputs(audit: Audit | ColourAudit, rules_name: str) -> dict[str, Any]:
    """The audit's text, JSON document and warnings, whichever kind it is."""
    if isinstance(audit, ColourAudit):
        from afterimage_video.perception.colour import (
            colour_audit_document,
            colour_audit_text,
            colour_audit_warnings,
        )

        return {
            "text": colour_audit_text(audit, rules_name),
            "document": colour_audit_document(audit),
            "warnings": colour_audit_warnings(audit),
        }
    from afterimage_video.perception.audit import audit_document, audit_text, audit_warnings

    return {
        "text": audit_text(audit, rules_name),
        "document": audit_document(audit),
        "warnings": audit_warnings(audit),
    }
