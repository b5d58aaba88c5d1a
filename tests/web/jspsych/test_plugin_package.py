"""The plugin's npm package: it packs (npm pack, which builds it first), its tarball holds
the builds and the package's papers, the browser build is the file the study folders get,
the vendored jsPsych files are the locked versions' own, and the module builds load. One
test, since each build rewrites dist/."""

from __future__ import annotations

import subprocess
import tarfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
PLUGIN = ROOT / "js" / "plugin-afterimage"
VENDOR = ROOT / "afterimage_video" / "web" / "jspsych" / "vendor"

pytestmark = pytest.mark.slow


def run(*argv: str, cwd: Path = PLUGIN) -> subprocess.CompletedProcess[str]:
    if not (PLUGIN / "node_modules" / "esbuild").is_dir():
        pytest.fail("no js/plugin-afterimage/node_modules: make test installs it (npm ci)")
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, check=False)


# The module builds as a bundler's user loads them (jsPsych's module wants a window).
LOAD = """
globalThis.window ??= globalThis;
const esm = (await import("./dist/index.js")).default;
const { createRequire } = await import("node:module");
const cjs = createRequire(import.meta.url)("./dist/index.cjs");
const plugin = cjs.default ?? cjs;
console.log([esm.info.name, esm.info.version, plugin.info.name, typeof esm.prototype.trial].join());
"""


def test_the_package_packs_and_its_browser_build_is_the_vendored_one(tmp_path: Path) -> None:
    packed = run("npm", "pack", "--silent", "--pack-destination", str(tmp_path))
    assert packed.returncode == 0, packed.stderr
    [tarball] = tmp_path.glob("*.tgz")
    assert tarball.name == "jspsych-contrib-plugin-afterimage-1.0.0.tgz"
    with tarfile.open(tarball) as archive:
        names = set(archive.getnames())
        browser = archive.extractfile("package/dist/index.browser.min.js")
        assert browser is not None
        built = browser.read()
    for name in ("package.json", "README.md", "CITATION.cff", "CHANGELOG.md", "LICENSE"):
        assert f"package/{name}" in names
    for name in ("index.js", "index.cjs", "index.browser.js", "index.browser.min.js"):
        assert f"package/dist/{name}" in names
    assert built == (VENDOR / "plugin-afterimage.js").read_bytes()
    assert b"refreshFromStamps" in built  # the engine, bundled in
    # The vendored jsPsych files are the locked versions' own, as --vendor writes them.
    checked = run("node", "build.mjs", "--check-vendor")
    assert checked.returncode == 0, checked.stderr
    # The module builds load as a bundler's user loads them.
    loaded = run("node", "--input-type=module", "-e", LOAD)
    assert loaded.returncode == 0, loaded.stderr
    assert loaded.stdout.strip() == "afterimage,1.0.0,afterimage,function"
