# Web page: the engine compiled to wasm, served from www/ (included by the Makefile).
#   make web-tools   install the wasm target, wasm-bindgen-cli (= Cargo.lock), chromium, e2e node packages
#   make web-build   cargo build the cdylib for wasm32 + wasm-bindgen (+ wasm-opt) into www/pkg (settings:
#                    wasm-pack.toml); the default view's first picture computed by that engine into
#                    www/first-picture.bin (scripts/first-picture.mjs); copies what the model page
#                    needs into www/ (web-model) and the lessons into www/lessons/ (web-lessons)
#   make dist        the built page as static files in dist/ (every top-level www/ file, pkg/, vendor/,
#                    lessons/)
#   make single      dist/wheelrail-offline.html: the site as one file that runs from file://, offline
#   make web-serve   build, then serve www/ on http://127.0.0.1:$(PORT)/ (PORT=8080 by default)
#   make web-test    wasm-bindgen tests on node (against native fixtures) + browser end-to-end tests (on dist/)
#   make web-test-ci the same, as make test runs it: the wasm tests beside the site's build, then the browsers
#   make web-test-firefox  the Firefox smoke suite alone (web-test-e2e runs it with the others)
#   make web-measure print the page's speed and size figures (headless chromium)
#   make web-compare OLD=dir [NEW=www]   the page's speed of two builds side by side, as ratios
#                    (each dir a www/ with its pkg/; OLD is e.g. a copy of www/ built at main)

PORT ?= 8080
WEB_CARGO ?= cargo
WEB_NODE ?= node

# Build settings live in wasm-pack.toml (one `key = value` a line); read them here.
web_toml = $(shell sed -n 's/^$(1) *= *"\{0,1\}\([^"]*\)"\{0,1\} *$$/\1/p' wasm-pack.toml | head -n1)
WEB_TARGET    := $(call web_toml,target)
WEB_OUT_DIR   := $(call web_toml,out-dir)
WEB_PROFILE   := $(call web_toml,profile)
WEB_CARGO_ARGS:= $(call web_toml,cargo-args)
WEB_OPT       := $(call web_toml,enabled)
WEB_OPT_FLAGS := $(call web_toml,flags)

# The wasm builds have a target directory of their own: cargo locks a target directory for a
# build, and make test runs the native tests while the wasm is built (nothing is shared between
# the two builds anyway: other targets, other profiles).
WEB_TARGET_DIR:= target/wasm
WEB_WASM_DIR  := $(WEB_TARGET_DIR)/wasm32-unknown-unknown/$(WEB_PROFILE)
WEB_WASM      := $(WEB_WASM_DIR)/wheelrail.wasm
WEB_WASM_OPT  := tests/e2e/node_modules/.bin/wasm-opt
WEB_FIXTURES  := target/web-fixtures
WEB_WASM_TESTS:= --test wasm
# The model page (www/model.html) renders docs/MODEL.md with the browser builds of
# marked and temml from the npm packages of the e2e tests (installed by web-tools,
# pinned by tests/e2e/package-lock.json); all are copied into www/ (git-ignored).
WEB_NODE_MODULES := tests/e2e/node_modules
WEB_VENDOR    := www/vendor
WEB_VENDORED  := $(WEB_NODE_MODULES)/marked/lib/marked.esm.js:marked.esm.js \
                 $(WEB_NODE_MODULES)/temml/dist/temml.min.js:temml.min.js \
                 $(WEB_NODE_MODULES)/temml/dist/Temml-Local.css:temml.css \
                 $(WEB_NODE_MODULES)/temml/dist/Temml.woff2:Temml.woff2
DIST          ?= dist

.PHONY: web-tools web-build web-model web-lessons web-serve web-test web-test-wasm web-test-e2e web-test-browsers web-test-ci web-fixtures web-measure web-compare dist single

web-tools:
	bash scripts/install-web-tools.sh

web-build:
	@bash scripts/phase.sh "wasm: build the page's engine"
	$(WEB_CARGO) build --lib --profile $(WEB_PROFILE) --target wasm32-unknown-unknown --target-dir $(WEB_TARGET_DIR) $(WEB_CARGO_ARGS)
	wasm-bindgen --target $(WEB_TARGET) --out-dir $(WEB_OUT_DIR) --no-typescript $(WEB_WASM)
ifeq ($(WEB_OPT),true)
	$(WEB_WASM_OPT) $(WEB_OPT_FLAGS) -o $(WEB_OUT_DIR)/wheelrail_bg.wasm $(WEB_OUT_DIR)/wheelrail_bg.wasm
endif
	$(WEB_NODE) scripts/first-picture.mjs www
	@$(MAKE) --no-print-directory web-model
	@$(MAKE) --no-print-directory web-lessons
	@echo "web-build: $(WEB_OUT_DIR)/wheelrail_bg.wasm $$(wc -c < $(WEB_OUT_DIR)/wheelrail_bg.wasm) bytes, $$(gzip -9c $(WEB_OUT_DIR)/wheelrail_bg.wasm | wc -c) gzipped"

web-model:
	@mkdir -p $(WEB_VENDOR)
	cp docs/MODEL.md www/MODEL.md
	@for pair in $(WEB_VENDORED); do \
	  src=$${pair%%:*}; dst=$(WEB_VENDOR)/$${pair##*:}; \
	  if [ ! -f "$$src" ]; then echo "web-model: $$src is missing: run make web-tools (npm ci in tests/e2e)" >&2; exit 1; fi; \
	  cp "$$src" "$$dst"; \
	done
	@echo "web-model: www/MODEL.md and $(WEB_VENDOR)/ ($$(ls $(WEB_VENDOR) | tr '\n' ' '))"

# The lessons page (www/lessons.html) reads lessons/NN-id.md through www/lessons/index.json, the
# files' names in order (git-ignored, like the copies).
WEB_LESSONS   := www/lessons
web-lessons:
	rm -rf $(WEB_LESSONS)
	@mkdir -p $(WEB_LESSONS)
	@set -- $$(ls lessons/*.md 2>/dev/null | LC_ALL=C sort); \
	  if [ $$# -gt 0 ]; then cp "$$@" $(WEB_LESSONS)/; fi; \
	  printf '[' > $(WEB_LESSONS)/index.json; sep=''; \
	  for f; do printf '%s"%s"' "$$sep" "$${f##*/}" >> $(WEB_LESSONS)/index.json; sep=', '; done; \
	  printf ']\n' >> $(WEB_LESSONS)/index.json; \
	  echo "web-lessons: $$# lessons into $(WEB_LESSONS)/"

# The static site: every top-level file of www/ (the pages, their scripts, styles and
# MODEL.md; any new top-level page, such as a gallery, comes along), the wasm and its
# bindings, the vendored renderers and the lessons. Nothing else: no tests, no dotfiles, no maps.
# The simulator's scripts are then bundled in place (scripts/bundle.mjs: fewer fetches on a first visit).
dist: web-build
	rm -rf $(DIST)
	mkdir -p $(DIST)/pkg $(DIST)/vendor $(DIST)/lessons
	find www -maxdepth 1 -type f ! -name '.*' ! -name '*.map' -exec cp {} $(DIST)/ \;
	find $(WEB_OUT_DIR) -type f ! -name '.*' ! -name '*.map' ! -name '*.d.ts' ! -name 'package.json' \
	  -exec sh -c 'for f; do mkdir -p "$(DIST)/pkg/$$(dirname "$${f#$(WEB_OUT_DIR)/}")"; cp "$$f" "$(DIST)/pkg/$${f#$(WEB_OUT_DIR)/}"; done' sh {} +
	cp $(WEB_VENDOR)/* $(DIST)/vendor/
	cp $(WEB_LESSONS)/* $(DIST)/lessons/
	$(WEB_NODE) scripts/bundle.mjs $(DIST)
	@echo "dist: $$(find $(DIST) -type f | wc -l) files, $$(du -sk $(DIST) | cut -f1) KiB: copy it to any static host (README: Publishing the page)"

# The site as one HTML file for a classroom without a server: every page, script, worker, style,
# the wasm and the docs inlined (esbuild bundles the modules); opened from disk it runs offline.
single: dist
	$(WEB_NODE) scripts/single.mjs $(DIST)

web-serve: web-build
	@echo "wheelrail: open http://127.0.0.1:$(PORT)/"
	PORT=$(PORT) $(WEB_NODE) scripts/serve.mjs www

# The native CLI the fixtures come from and the browser tests compare with:
# WEB_CLI names a built binary (make test passes the test build's), else a
# release build through cargo.
WEB_CLI ?=
WEB_CLI_CMD = $(if $(WEB_CLI),$(WEB_CLI),$(WEB_CARGO) run --release --quiet --)

# The native CLI's answers, which the wasm tests must reproduce (tests/wasm/engine.rs).
web-fixtures:
	mkdir -p $(WEB_FIXTURES)
	$(WEB_CLI_CMD) simulate --format json --out $(WEB_FIXTURES)/simulate.json
	$(WEB_CLI_CMD) pce --preset marr --format json --out $(WEB_FIXTURES)/pce_marr.json
	$(WEB_CLI_CMD) pce --uncertain marr --alpha 0 --beta 0 --format json --out $(WEB_FIXTURES)/pce_marr_uniform.json
	$(WEB_CLI_CMD) pce --preset marr --adaptive --set t_end=1 --format json --out $(WEB_FIXTURES)/pce_marr_adaptive.json

web-test-wasm: web-fixtures
	@bash scripts/phase.sh "wasm: the engine's tests on node"
	CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
	  $(WEB_CARGO) test --release --target wasm32-unknown-unknown --target-dir $(WEB_TARGET_DIR) $(WEB_CARGO_ARGS) $(WEB_WASM_TESTS)

# The browser tests run on dist/, the site as published, served by a plain static server.
web-test-e2e: dist single web-fixtures
	@$(MAKE) --no-print-directory web-test-browsers

# The browser tests alone, on a dist/ already built: E2E_JOBS test files at once (each file its own
# browser and server). Two on two cores: a browser test waits much of its time (a launch, a
# poll, the CLI it compares with), and no test bounds a wall-clock time; a file that fails beside
# another runs once more alone (scripts/e2e.sh says why).
E2E_JOBS ?= 2
web-test-browsers:
	@bash scripts/phase.sh "browsers: the page's end-to-end tests ($(E2E_JOBS) files at once)"
	cd tests/e2e && WHEELRAIL_WWW=$(abspath $(DIST)) WHEELRAIL_CLI="$(WEB_CLI)" bash ../../scripts/e2e.sh $(E2E_JOBS)

# Firefox: tests/e2e/firefox.test.mjs drives Debian's firefox-esr over WebDriver BiDi
# (puppeteer-core). It is one of the *.test.mjs above; this target runs it alone.
.PHONY: web-test-firefox
web-test-firefox: dist web-fixtures
	cd tests/e2e && WHEELRAIL_WWW=$(abspath $(DIST)) $(WEB_NODE) --test --test-concurrency=1 firefox.test.mjs

web-test: web-test-wasm web-test-e2e

# make test's order: the wasm tests on node while the site is built, two jobs at once (each
# mostly one core: the test binary's LTO link and node; wasm-bindgen and wasm-opt), their
# output kept whole a target, and EXTRA_JOBS beside them (make test: the native tests); then the
# browser tests.
EXTRA_JOBS ?=
web-test-ci:
	$(MAKE) --no-print-directory -j3 --output-sync=target web-test-wasm single $(EXTRA_JOBS)
	@$(MAKE) --no-print-directory web-test-browsers

web-measure: web-build
	$(WEB_NODE) tests/e2e/measure.mjs

NEW ?= www
web-compare: web-build
	@test -n "$(OLD)" || { echo "web-compare: set OLD=<a www/ directory with a built pkg/>"; exit 2; }
	$(WEB_NODE) scripts/compare-wasm.mjs $(OLD)/pkg $(NEW)/pkg
	$(WEB_NODE) tests/e2e/compare.mjs $(OLD) $(NEW)
