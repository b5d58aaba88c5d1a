# Every target sets up what it needs: its own virtualenv with the package in it, at exactly
# the versions in uv.lock (uv sync --locked fails if the lock is stale against pyproject.toml).
PYTHON ?= python3
VENV := .venv
# uv itself, at the one version tools/uv-requirements.txt names by hash, in a folder of its own.
TOOLS := .tools
UV := $(TOOLS)/bin/uv
# uv may use only the Python given, never download one of its own.
export UV_PYTHON_DOWNLOADS := never
SYNC := $(UV) sync --locked --python $(PYTHON)
# The tree that the linters and the type checker read.
LINTED := afterimage_video tests bench tools
# The browser pages' JavaScript: what ESLint reads (tsc reads what tsconfig.json names), and
# its tests under Node (node:test), the engine's rules without a browser.
JS_LINTED := afterimage_video/web tests/web eslint.config.mjs js/plugin-afterimage/src js/plugin-afterimage/test js/plugin-afterimage/build.mjs
NODE_TESTS := $(wildcard tests/web/*.test.mjs)
# The jsPsych plugin, an npm package of its own: esbuild, jsPsych and the plugins the study
# folders vendor, at the versions its package-lock.json pins. Its install scripts are not
# run: esbuild's only checks the binary its platform package brings.
PLUGIN := js/plugin-afterimage
PLUGIN_INSTALLED := $(PLUGIN)/node_modules/.installed-by-npm-ci
# ESLint, TypeScript and their plugins at exactly the versions in package-lock.json, in
# node_modules/ (npm ci, again only when the lock or package.json is newer than the install;
# a stamp of our own, since npm rewrites its node_modules/.package-lock.json without
# installing when it only updates the lock).
NODE_BIN := node_modules/.bin
NPM_INSTALLED := node_modules/.installed-by-npm-ci

.PHONY: test test-sweep test-latest checks python-checks js-checks js-lint js-types videos lock lock-upgrade gallery vendor clean

$(NPM_INSTALLED): package-lock.json package.json
	npm ci --no-audit --no-fund --loglevel=error
	touch $(NPM_INSTALLED)

$(PLUGIN_INSTALLED): $(PLUGIN)/package-lock.json $(PLUGIN)/package.json
	cd $(PLUGIN) && npm ci --no-audit --no-fund --loglevel=error --ignore-scripts
	touch $(PLUGIN_INSTALLED)

# Straight into the folder by the Python's own pip (a virtualenv first costs seconds); where
# that fails (Debian's Python without python3-pip, an older pip), through a virtualenv's,
# which says what went wrong if anything still does.
PIP_UV := install --isolated --quiet --disable-pip-version-check --require-hashes --no-deps \
	-r tools/uv-requirements.txt
$(UV): tools/uv-requirements.txt
	rm -rf $(TOOLS)
	$(PYTHON) -m pip $(PIP_UV) --root-user-action=ignore --target $(TOOLS) 2>/dev/null \
		|| { rm -rf $(TOOLS) && $(PYTHON) -m venv $(TOOLS) && $(TOOLS)/bin/pip $(PIP_UV); }
	touch $(UV)

test: $(UV)
	$(SYNC)
	$(MAKE) --no-print-directory checks BIN=$(VENV)/bin

# The sweeps' costliest cases (marked sweep: every profile at 4K, 8K UHD and the largest size,
# every whole frame rate), minutes of encoding that make test leaves to this target; CI runs
# both.
test-sweep: $(UV)
	$(SYNC)
	sh tools/ensure-test-tools
	$(VENV)/bin/pytest -q -n auto -m sweep

# The same checks against the newest release of every dependency and tool, in a virtualenv
# of its own: a new mypy or numpy is met here before users meet it. Not part of CI.
test-latest: $(UV)
	$(UV) venv --quiet --allow-existing --python $(PYTHON) .venv-latest
	$(UV) pip install --python .venv-latest --upgrade --editable . --group dev
	$(MAKE) --no-print-directory checks BIN=.venv-latest/bin

# The Python and the JavaScript checks side by side (mypy; ESLint; tsc and the Node tests:
# each mostly one process, the three on two cores), then pytest on every core.
checks:
	sh tools/ensure-test-tools
	$(MAKE) --no-print-directory -j3 --output-sync=target python-checks js-lint js-types \
		BIN=$(BIN)
	$(BIN)/pytest -q -n auto -m "not sweep"

python-checks:
	$(BIN)/ruff check $(LINTED)
	$(BIN)/ruff format --check $(LINTED)
	$(BIN)/mypy afterimage_video

js-checks: js-lint js-types

js-lint: $(NPM_INSTALLED) $(PLUGIN_INSTALLED)
	$(NODE_BIN)/eslint --max-warnings 0 $(JS_LINTED)

js-types: $(NPM_INSTALLED) $(PLUGIN_INSTALLED)
	$(NODE_BIN)/tsc --project tsconfig.json
	$(NODE_BIN)/tsc --project js/plugin-afterimage/tsconfig.json
	$(NODE_BIN)/tsc --project tsconfig.study.json
	$(NODE_BIN)/tsc --project tsconfig.study-experiment.json
	node --test --test-reporter=dot $(NODE_TESTS)
	cd $(PLUGIN) && npm test --silent

# Every preset in presets/ into videos/ (clip + manifest), two at a time; presets whose
# output is up to date with their content (and the code) are skipped. The package alone:
# the test tools are neither needed nor removed.
videos: $(UV)
	$(SYNC) --no-dev --inexact
	$(VENV)/bin/afterimage-video presets export --jobs 2 --out videos

# uv.lock again after a change to pyproject.toml, keeping every other version as it is.
lock: $(UV)
	$(UV) lock --python $(PYTHON)

# Every locked version moved on to the newest release: then `make test`, and commit both.
lock-upgrade: $(UV)
	$(UV) lock --upgrade --python $(PYTHON)

# three.js as the xr page inlines it (afterimage_video/web/vendor/three.min.js), built from the
# locked npm package by the locked esbuild: after moving three on in package.json, then commit
# it (tests/web/test_xr_page.py builds it again and compares).
vendor: $(NPM_INSTALLED)
	sh tools/vendor-three

clean:
	rm -rf $(VENV) .venv-latest $(TOOLS) build *.egg-info node_modules $(PLUGIN)/node_modules \
		$(PLUGIN)/dist

# The pictures of the README and docs/ (docs/gallery/), drawn by the tool itself; GALLERY_FLAGS passes
# options to tools/gallery.py, e.g. GALLERY_FLAGS="--font FILE --letter-height 6".
gallery: $(UV)
	$(SYNC)
	$(VENV)/bin/python tools/gallery.py $(GALLERY_FLAGS)
