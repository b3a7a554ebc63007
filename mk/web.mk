# Web page: the engine compiled to wasm, served from www/ (included by the Makefile).
#   make web-tools   install the wasm target, wasm-bindgen-cli (= Cargo.lock), chromium, e2e node packages
#   make web-build   cargo build the cdylib for wasm32 + wasm-bindgen (+ wasm-opt) into www/pkg (settings:
#                    wasm-pack.toml); copies ../shared/SPEC.md to www/SPEC.md when present (WEB_SPEC=… overrides)
#   make web-serve   build, then serve www/ on http://127.0.0.1:$(PORT)/ (PORT=8080 by default)
#   make web-test    wasm-bindgen tests on node (against native fixtures) + browser end-to-end tests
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

WEB_WASM_DIR  := target/wasm32-unknown-unknown/$(WEB_PROFILE)
WEB_WASM      := $(WEB_WASM_DIR)/wheelrail.wasm
WEB_WASM_OPT  := tests/e2e/node_modules/.bin/wasm-opt
WEB_FIXTURES  := target/web-fixtures
WEB_WASM_TESTS:= $(patsubst tests/%.rs,--test %,$(wildcard tests/wasm_*.rs))
# The model specification lives beside the repository, not in it; the page's
# spec.html shows the copy in www/ (git-ignored), or says where it lives.
WEB_SPEC      ?= ../shared/SPEC.md

.PHONY: web-tools web-build web-serve web-test web-test-wasm web-test-e2e web-fixtures web-measure web-compare

web-tools:
	bash scripts/install-web-tools.sh

web-build:
	$(WEB_CARGO) build --lib --profile $(WEB_PROFILE) --target wasm32-unknown-unknown $(WEB_CARGO_ARGS)
	wasm-bindgen --target $(WEB_TARGET) --out-dir $(WEB_OUT_DIR) --no-typescript $(WEB_WASM)
ifeq ($(WEB_OPT),true)
	$(WEB_WASM_OPT) $(WEB_OPT_FLAGS) -o $(WEB_OUT_DIR)/wheelrail_bg.wasm $(WEB_OUT_DIR)/wheelrail_bg.wasm
endif
	@if [ -f "$(WEB_SPEC)" ]; then cp "$(WEB_SPEC)" www/SPEC.md && echo "web-build: copied $(WEB_SPEC) to www/SPEC.md"; \
	else echo "web-build: no $(WEB_SPEC): the page's spec link says where the specification lives"; fi
	@echo "web-build: $(WEB_OUT_DIR)/wheelrail_bg.wasm $$(wc -c < $(WEB_OUT_DIR)/wheelrail_bg.wasm) bytes, $$(gzip -9c $(WEB_OUT_DIR)/wheelrail_bg.wasm | wc -c) gzipped"

web-serve: web-build
	@echo "wheelrail: open http://127.0.0.1:$(PORT)/"
	PORT=$(PORT) $(WEB_NODE) scripts/serve.mjs www

# The native CLI's answers, which the wasm tests must reproduce (tests/wasm_engine.rs).
web-fixtures:
	mkdir -p $(WEB_FIXTURES)
	$(WEB_CARGO) run --release --quiet -- simulate --format json --out $(WEB_FIXTURES)/simulate.json
	$(WEB_CARGO) run --release --quiet -- pce --preset marr --format json --out $(WEB_FIXTURES)/pce_marr.json
	$(WEB_CARGO) run --release --quiet -- pce --uncertain marr --alpha 0 --beta 0 --format json --out $(WEB_FIXTURES)/pce_marr_uniform.json
	$(WEB_CARGO) run --release --quiet -- pce --preset marr --adaptive --set t_end=1 --format json --out $(WEB_FIXTURES)/pce_marr_adaptive.json

web-test-wasm: web-fixtures
	CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
	  $(WEB_CARGO) test --release --target wasm32-unknown-unknown $(WEB_CARGO_ARGS) $(WEB_WASM_TESTS)

web-test-e2e: web-build
	cd tests/e2e && $(WEB_NODE) --test --test-concurrency=1 *.test.mjs

web-test: web-test-wasm web-test-e2e

web-measure: web-build
	$(WEB_NODE) tests/e2e/measure.mjs

NEW ?= www
web-compare: web-build
	@test -n "$(OLD)" || { echo "web-compare: set OLD=<a www/ directory with a built pkg/>"; exit 2; }
	$(WEB_NODE) scripts/compare-wasm.mjs $(OLD)/pkg $(NEW)/pkg
	$(WEB_NODE) tests/e2e/compare.mjs $(OLD) $(NEW)
