"""The studio's web app: one page, and the JSON routes its script calls.

    GET  /                  the page (the token in ?token= becomes a cookie, then a redirect)
    GET  /static/NAME       the page's script and style (web/studio.js, web/studio.css)
    GET  /img/HASH.png      an image of an update, by its content's hash
    POST /api/render        settings -> the images' addresses, the audit's scores, notes
    POST /api/audit         settings -> the audit with OCR (tesseract; slower)
    POST /api/upload        ?kind=font|svg|image|grid&name=N, the file as the body
    POST /api/rules         {name, pairs} -> a stored rule set and `rules show`'s report
    POST /api/open          a preset's TOML as the body -> its settings
    POST /api/player        settings -> the address of its player page
    GET  /player/ID         the player page (web/player.html with engine.js: one engine)
    POST /api/export        {settings, format} -> a job; GET /api/jobs/ID -> its state
    GET  /download/NAME     an exported file (only names the studio made)

Every request passes the guard first (studio/guard.py). The work of a route runs in a
worker thread, one render at a time, so that the server goes on answering meanwhile.
Bad input is answered with the command line's message (200, ok false): never a 500.
"""

from __future__ import annotations

import itertools
import json
import threading
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from anyio import to_thread
from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import (
    FileResponse,
    HTMLResponse,
    JSONResponse,
    PlainTextResponse,
    RedirectResponse,
    Response,
)
from starlette.routing import Route

from afterimage_video.errors import AfterimageError, InputError
from afterimage_video.sourcefile import MAX_TOML_BYTES
from afterimage_video.studio.exports import FORMATS, Exports
from afterimage_video.studio.guard import COOKIE, Guard, GuardMiddleware, query_token
from afterimage_video.studio.live import Live, problem_of
from afterimage_video.studio.workspace import Workspace, check_upload_size, upload_kind

_T = TypeVar("_T")
STATIC = {"studio.js": "text/javascript", "studio.css": "text/css"}
PAGE_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:;"
    " connect-src 'self'; frame-src 'self'; form-action 'none'; frame-ancestors 'none';"
    " base-uri 'none'"
)
# The player page's own policy (web/player.html), and only the studio may frame it.
PLAYER_POLICY = (
    "default-src 'none'; img-src data: blob:; style-src 'unsafe-inline';"
    " script-src 'unsafe-inline'; frame-ancestors 'self'"
)
MAX_SETTINGS_BYTES = MAX_TOML_BYTES  # the page's settings are a preset's keys
PLAYERS_KEPT = 4


@dataclass(frozen=True)
class StudioConfig:
    """What the command line gives the studio: its folder, its first settings, its guard."""

    out: Path
    settings: Mapping[str, Any]
    guard: Guard


def _static(name: str) -> str:
    from afterimage_video.web.page import page_file

    return page_file(name)


_DATA = '<script type="application/json" id="studio-data">{}</script>'


def page_data(settings: Mapping[str, Any]) -> dict[str, Any]:
    """What the page needs besides its settings: the rule sets' pairs (to start a custom one
    from), the shipped display profiles' names, the patterns."""
    from afterimage_video.rendering.display import shipped_displays_dir
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
    from afterimage_video.shapes.grids.patterns import PATTERNS

    return {
        "settings": dict(settings),
        "rule_sets": {name: rules.as_triples() for name, rules in BUILTIN_RULE_SETS.items()},
        "displays": sorted(path.stem for path in shipped_displays_dir().glob("*.toml")),
        "patterns": list(PATTERNS),
    }


def page_html(settings: Mapping[str, Any]) -> str:
    from afterimage_video.web.page import data_json, page_file

    page = page_file("studio.html")
    if _DATA not in page:
        raise ValueError("web/studio.html has no studio-data element")
    return page.replace(_DATA, _DATA.replace("{}", data_json(page_data(settings))))


def _ok_false(message: str, field: str = "general") -> JSONResponse:
    return JSONResponse({"ok": False, "error": {"message": message, "field": field}})


async def _body(request: Request, limit: int, what: str) -> bytes:
    """The request's body, refused past `limit` bytes (before reading it all)."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        message = f"{what} larger than {limit:,} bytes: refused"
        raise InputError(message)
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            message = f"{what} larger than {limit:,} bytes: refused"
            raise InputError(message)
        chunks.append(chunk)
    return b"".join(chunks)


async def _json(request: Request) -> dict[str, Any]:
    data = await _body(request, MAX_SETTINGS_BYTES, "settings")
    try:
        value = json.loads(data)
    except (ValueError, RecursionError):
        raise InputError("the request is not JSON") from None
    if not isinstance(value, dict):
        raise InputError("the request is not a JSON object")
    return value


def _settings(value: Any) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise InputError("settings: give a preset's keys as a JSON object")
    return value


class Studio:
    """The app's state: the folder, the live view, the exports, the player pages."""

    def __init__(self, config: StudioConfig) -> None:
        self.config = config
        self.space = Workspace(config.out)
        self.live = Live(self.space)
        self.exports = Exports(self.space)
        self.players: OrderedDict[str, str] = OrderedDict()
        self._player_ids = itertools.count(1)
        self._render_lock = threading.Lock()

    async def run(self, work: Callable[[], _T]) -> _T:
        return await to_thread.run_sync(work)

    async def rendering(self, work: Callable[[], _T]) -> _T:
        def locked() -> _T:
            with self._render_lock:
                return work()

        return await to_thread.run_sync(locked)

    # Routes.
    async def page(self, request: Request) -> Response:
        token = query_token(request.url.query)
        if token is not None:  # the printed address: keep the token as a cookie, drop it here
            response: Response = RedirectResponse("/", status_code=303)
            response.set_cookie(COOKIE, token, httponly=True, samesite="strict")
            return response
        response = HTMLResponse(page_html(self.config.settings))
        response.headers["content-security-policy"] = PAGE_POLICY
        return response

    async def static(self, request: Request) -> Response:
        name = request.path_params["name"]
        if name not in STATIC:
            return PlainTextResponse("not found\n", status_code=404)
        return Response(_static(name), media_type=STATIC[name])

    async def image(self, request: Request) -> Response:
        png = self.live.by_digest.get(request.path_params["digest"])
        if png is None:
            return PlainTextResponse("not found\n", status_code=404)
        headers = {"cache-control": "private, max-age=86400, immutable"}
        return Response(png, media_type="image/png", headers=headers)

    async def render(self, request: Request) -> Response:
        try:
            body = await _json(request)
            settings = _settings(body.get("settings"))
        except InputError as error:
            return _ok_false(str(error))
        have = body.get("have")
        shown = {url for url in have if isinstance(url, str)} if isinstance(have, list) else set()
        return JSONResponse(await self.rendering(lambda: self.live.update(settings, shown)))

    async def audit(self, request: Request) -> Response:
        try:
            settings = _settings((await _json(request)).get("settings"))
        except InputError as error:
            return _ok_false(str(error))
        return JSONResponse(await self.run(lambda: self.live.audit(settings)))

    async def upload(self, request: Request) -> Response:
        kind_name = request.query_params.get("kind", "")
        name = request.query_params.get("name", "")
        try:
            kind = upload_kind(kind_name)
            if "content-length" in request.headers:
                check_upload_size(kind, name, int(request.headers["content-length"] or 0))
            try:
                data = await _body(request, kind.limit, "upload")
            except InputError:  # past the bound: said as the command line says it
                check_upload_size(kind, name, kind.limit + 1)
                raise
            stored = await self.run(lambda: self.space.store(kind_name, name, data))
        except (InputError, ValueError) as error:
            return _ok_false(str(error), "upload")
        return JSONResponse({"ok": True, "name": stored})

    async def rules(self, request: Request) -> Response:
        try:
            body = await _json(request)
            stored, report = await self.run(
                lambda: self.space.store_rule_set(body.get("name"), body.get("pairs"))
            )
        except AfterimageError as error:
            return _ok_false(str(error), "rules")
        return JSONResponse({"ok": True, "rules": stored, "report": report})

    async def open_preset(self, request: Request) -> Response:
        from afterimage_video.studio.opening import settings_of_text

        try:
            text = (await _body(request, MAX_TOML_BYTES, "preset")).decode("utf-8")
            settings = await self.run(lambda: settings_of_text(text, self.space))
        except (AfterimageError, UnicodeDecodeError) as error:
            return _ok_false(str(error), "open")
        return JSONResponse({"ok": True, "settings": settings})

    async def player(self, request: Request) -> Response:
        try:
            settings = _settings((await _json(request)).get("settings"))
            page = await self.rendering(lambda: self.live.player_page(settings))
        except AfterimageError as error:
            problem = problem_of(error, {}, self.live.path)
            return _ok_false(problem.message, problem.field)
        ident = str(next(self._player_ids))
        self.players[ident] = page
        while len(self.players) > PLAYERS_KEPT:
            self.players.popitem(last=False)
        return JSONResponse({"ok": True, "url": f"/player/{ident}"})

    async def player_page(self, request: Request) -> Response:
        page = self.players.get(request.path_params["ident"])
        if page is None:
            return PlainTextResponse("not found\n", status_code=404)
        response = HTMLResponse(page)
        response.headers["content-security-policy"] = PLAYER_POLICY
        return response

    async def export(self, request: Request) -> Response:
        try:
            body = await _json(request)
            fmt = body.get("format")
            if fmt not in FORMATS:
                message = f"export format {fmt!r}: give one of {', '.join(FORMATS)}"
                raise InputError(message)
            settings = _settings(body.get("settings"))
            seq = await self.run(lambda: self.live.sequence(settings))
        except AfterimageError as error:
            problem = problem_of(error, {}, self.live.path)
            return _ok_false(problem.message, problem.field)

        def said(error: AfterimageError) -> str:
            return problem_of(error, settings, self.live.path).message

        job = self.exports.start(seq, str(fmt), said)
        return JSONResponse({"ok": True, "job": job.document()})

    async def job(self, request: Request) -> Response:
        ident = request.path_params["ident"]
        job = self.exports.jobs.get(int(ident)) if ident.isdigit() else None
        if job is None:
            return PlainTextResponse("not found\n", status_code=404)
        return JSONResponse(job.document())

    async def download(self, request: Request) -> Response:
        name = request.path_params["name"]
        path = self.space.download(name)
        if path is None:
            return PlainTextResponse("not found\n", status_code=404)
        return FileResponse(path, filename=name)


def studio_app(config: StudioConfig) -> Starlette:
    """The ASGI app, guarded."""
    studio = Studio(config)
    routes = [
        Route("/", studio.page),
        Route("/favicon.ico", lambda request: Response(status_code=204)),
        Route("/static/{name}", studio.static),
        Route("/img/{digest}.png", studio.image),
        Route("/api/render", studio.render, methods=["POST"]),
        Route("/api/audit", studio.audit, methods=["POST"]),
        Route("/api/upload", studio.upload, methods=["POST"]),
        Route("/api/rules", studio.rules, methods=["POST"]),
        Route("/api/open", studio.open_preset, methods=["POST"]),
        Route("/api/player", studio.player, methods=["POST"]),
        Route("/player/{ident}", studio.player_page),
        Route("/api/export", studio.export, methods=["POST"]),
        Route("/api/jobs/{ident}", studio.job),
        Route("/download/{name}", studio.download),
    ]
    app = Starlette(routes=routes, middleware=[Middleware(GuardMiddleware, guard=config.guard)])
    app.state.studio = studio
    return app
