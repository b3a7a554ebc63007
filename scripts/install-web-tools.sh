#!/usr/bin/env bash
# Installs what the web build and the browser tests need, skipping whatever is
# already there (idempotent; safe to run on every `make test`):
#   - the Rust target wasm32-unknown-unknown
#   - wasm-bindgen-cli at exactly the wasm-bindgen version in Cargo.lock
#     (brings wasm-bindgen-test-runner too)
#   - Debian's chromium and firefox-esr (for the e2e tests; never a downloaded browser;
#     WEB_TOOLS_NO_BROWSER=1 skips them)
#   - the e2e node packages via npm ci: playwright-core (chromium) and puppeteer-core
#     (firefox-esr), neither downloading a browser, binaryen@132, whose wasm-opt
#     the build runs (wasm-pack.toml [wasm-opt]), and esbuild, which bundles the
#     offline single file (make single, scripts/single.mjs)
set -euo pipefail
cd "$(dirname "$0")/.."
log() { echo "install-web-tools: $*"; }

# 1. Rust target
if rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  log "wasm32-unknown-unknown: present"
else
  log "adding rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

# 2. wasm-bindgen CLI, the same version as the wasm-bindgen crate in Cargo.lock
want=$(awk '/^name = "wasm-bindgen"$/ {getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)
if [ -z "$want" ]; then echo "install-web-tools: no wasm-bindgen in Cargo.lock" >&2; exit 1; fi
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" = "$want" ] && command -v wasm-bindgen-test-runner >/dev/null; then
  log "wasm-bindgen-cli $have: present"
else
  log "installing wasm-bindgen-cli $want (was: ${have:-none}; takes a few minutes)"
  # Without its default TLS feature: the runner's TLS only downloads web drivers,
  # which our tests never do (they run on node), and it brings aws-lc-sys, a C
  # library built with cmake: 16 crates of the 166 and much of the install's time.
  cargo install wasm-bindgen-cli --version "$want" --no-default-features --force
fi

# 3. The browsers from Debian (only for the browser tests): chromium, and firefox-esr for the
#    Firefox smoke suite; one apt-get update for whichever is missing
if [ "${WEB_TOOLS_NO_BROWSER:-0}" != 1 ]; then
  missing=()
  # Versions from dpkg, not from running the browsers: a `chromium --version` here
  # was followed, in every fresh clone, by cargo's probe of the wasm32 target
  # failing (rustc read the wrapper's "ls: cannot access …/extensions/*" as
  # its source), and cargo caches that failure in target/.rustc_info.json.
  for pkg in chromium firefox-esr; do
    if [ -x "/usr/bin/$pkg" ]; then
      log "$pkg: present ($(dpkg-query -W -f='${Version}' "$pkg" 2>/dev/null || echo '?'))"
    else
      missing+=("$pkg")
    fi
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    log "installing ${missing[*]} from Debian"
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
    $SUDO apt-get update
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}" fonts-dejavu-core
  fi
fi

# 4. Node packages of the e2e tests (lock file committed; no browser download)
e2e=tests/e2e
stamp=$e2e/node_modules/.lock-stamp
if [ -f "$stamp" ] && cmp -s "$stamp" "$e2e/package-lock.json"; then
  log "e2e node_modules: up to date"
else
  log "npm ci in $e2e"
  (cd "$e2e" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund)
  cp "$e2e/package-lock.json" "$stamp"
fi
log "done"
