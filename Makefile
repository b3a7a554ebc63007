# The two commands of the README:
#   make run    build and serve the web page (http://127.0.0.1:$(PORT)/); without
#               the page, run the CLI on the paper's default case
#   make test   install what a fresh machine lacks, then run every test suite
# Other targets: make bench (speed figures), make lint, make dist (the page as static
# files in dist/, to publish; mk/web.mk).

PORT ?= 8080
CARGO ?= cargo

# The web page's build, serve and test targets (web-tools, web-build, web-serve, web-test).
-include mk/web.mk

.PHONY: run test test-native test-native-build test-native-run bench lint cli-default

# On a fresh machine the page's build tools (wasm target, wasm-bindgen CLI,
# wasm-opt from npm) are installed first; the browser is only for tests.
run:
	@if [ -f www/index.html ] && [ -f mk/web.mk ]; then \
	  WEB_TOOLS_NO_BROWSER=1 $(MAKE) --no-print-directory web-tools && \
	  $(MAKE) --no-print-directory web-serve PORT=$(PORT); \
	else $(MAKE) --no-print-directory cli-default; fi

cli-default:
	$(CARGO) run --release -- simulate --series F_n,a,b,mu_slip,mu_stick,mu_total --format csv --out target/default.csv
	@echo "wrote target/default.csv (the paper's default case; every output: cargo run --release -- simulate)"

# The CLI that `make test` writes the fixtures with and the browser tests
# compare against: the test build's own binary. No build setting changes the
# engine's IEEE arithmetic, so it gives a release build's numbers bit for bit,
# and the crate graph is not built a second time with LTO.
TEST_CLI := $(abspath target/debug/wheelrail)

# Every suite: the engine's unit and integration tests natively, then the
# wasm tests on node and the browser tests (mk/web.mk), after installing
# whatever is missing (idempotent). Each phase is announced with the clock and
# the time since the start (scripts/phase.sh).
# The native tests run beside the wasm build (mk/web.mk web-test-ci): that build is long
# stretches of one core (the engine's one codegen unit, its LTO link, wasm-opt), which the tests fill.
test:
	@bash scripts/phase.sh begin
	@$(MAKE) --no-print-directory test-native-build WEB_CLI=$(TEST_CLI)
	@if [ -f mk/web.mk ]; then \
	  bash scripts/phase.sh "install what is missing (make web-tools)" && \
	  $(MAKE) --no-print-directory web-tools && \
	  $(MAKE) --no-print-directory web-test-ci WEB_CLI=$(TEST_CLI) EXTRA_JOBS=test-native-run; \
	else $(MAKE) --no-print-directory test-native-run; fi
	@bash scripts/phase.sh end

# The native CLI's fixtures before the tests run: tests/wasm/engine.rs also
# runs natively and reads them when present, so ones left by an older engine
# would fail it.
test-native: test-native-build
	@$(MAKE) --no-print-directory test-native-run

test-native-build:
	@bash scripts/phase.sh "native: build every target's tests"
	$(CARGO) test --all-targets --no-run
	@if [ -f mk/web.mk ]; then bash scripts/phase.sh "native: the CLI's fixtures" && \
	  $(MAKE) --no-print-directory web-fixtures; fi

test-native-run:
	@bash scripts/phase.sh "native: run the tests"
	$(CARGO) test --all-targets

bench:
	$(CARGO) run --release -- bench
	$(CARGO) bench -p wheelrail-bench --bench engine

lint:
	$(CARGO) clippy --workspace --all-targets -- -D warnings
