#!/usr/bin/env bash
# The browser tests (mk/web.mk web-test-browsers), JOBS test files at once. Two at once on two
# cores shortens make test by minutes, but a loaded machine can lose a race that the same file
# wins alone (a font still loading when the page moves on, a study over before a poll sees it).
# So a file that fails beside another is run once more alone, and the run fails if it fails
# alone too; the log names every file run again.  Usage: scripts/e2e.sh JOBS (in tests/e2e)
set -uo pipefail
jobs=${1:-2}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
node --test --test-concurrency="$jobs" --test-reporter=tap ./*.test.mjs | tee "$log"
rc=${PIPESTATUS[0]}
[ "$rc" = 0 ] && exit 0
[ "$jobs" = 1 ] && exit "$rc"
failed=$(grep -A8 '^not ok' "$log" | sed -n "s#^ *location: '\(.*/\)\{0,1\}\([^/]*\.test\.mjs\):[0-9]*:[0-9]*'\$#\2#p" | sort -u)
if [ -z "$failed" ]; then echo "e2e: a failure outside any test file's tests: not run again" >&2; exit "$rc"; fi
echo "e2e: failed beside another file, now run alone: $(echo $failed)" >&2
# shellcheck disable=SC2086
node --test --test-concurrency=1 --test-reporter=tap $failed
