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

.PHONY: run test test-native bench lint cli-default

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

# Every suite: the engine's unit and integration tests natively, then the
# wasm tests on node and the browser tests (mk/web.mk), after installing
# whatever is missing (idempotent).
test: test-native
	@if [ -f mk/web.mk ]; then $(MAKE) --no-print-directory web-tools && $(MAKE) --no-print-directory web-test; fi

# The native CLI's fixtures first: tests/wasm_engine.rs also runs natively and
# reads them when present, so ones left by an older engine would fail it.
test-native:
	@if [ -f mk/web.mk ]; then $(MAKE) --no-print-directory web-fixtures; fi
	$(CARGO) test --all-targets

bench:
	$(CARGO) run --release -- bench
	$(CARGO) bench --bench engine

lint:
	$(CARGO) clippy --all-targets -- -D warnings
