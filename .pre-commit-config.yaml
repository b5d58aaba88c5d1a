# The same linters as `make test`, from the virtualenv and node_modules/ that `make test`
# sets up at the locked versions (no hook downloads a tool of its own): `make test` once,
# then `.venv/bin/pre-commit install`.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check afterimage_video tests bench tools
        language: system
        types: [python]
        pass_filenames: false
      - id: ruff-format
        name: ruff format --check
        entry: .venv/bin/ruff format --check afterimage_video tests bench tools
        language: system
        types: [python]
        pass_filenames: false
      - id: mypy
        name: mypy (strict)
        entry: .venv/bin/mypy afterimage_video
        language: system
        types: [python]
        pass_filenames: false
      - id: eslint
        name: eslint (the pages' JavaScript)
        entry: node_modules/.bin/eslint --max-warnings 0 afterimage_video/web tests/web eslint.config.mjs js/plugin-afterimage/src js/plugin-afterimage/test js/plugin-afterimage/build.mjs
        language: system
        files: \.(js|mjs)$
        pass_filenames: false
      - id: tsc
        name: tsc --checkJs (the pages' JavaScript)
        entry: node_modules/.bin/tsc --project tsconfig.json
        language: system
        files: (\.(js|d\.ts)|tsconfig\.json)$
        pass_filenames: false
      - id: tsc-plugin
        name: tsc --checkJs (the jsPsych plugin)
        entry: node_modules/.bin/tsc --project js/plugin-afterimage/tsconfig.json
        language: system
        files: (\.(js|d\.ts)|tsconfig\.json)$
        pass_filenames: false
      - id: tsc-study
        name: tsc --checkJs (a jspsych study folder's scripts)
        entry: node_modules/.bin/tsc --project tsconfig.study.json
        language: system
        files: (\.(js|d\.ts)|tsconfig.*\.json)$
        pass_filenames: false
      - id: tsc-study-experiment
        name: tsc --checkJs (an experiment --jspsych folder's scripts)
        entry: node_modules/.bin/tsc --project tsconfig.study-experiment.json
        language: system
        files: (\.(js|d\.ts)|tsconfig.*\.json)$
        pass_filenames: false
