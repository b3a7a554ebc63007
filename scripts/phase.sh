#!/usr/bin/env bash
# Announces a phase of `make test` (or of any target that calls it) with the clock and the time since the run
# began (`phase.sh begin` starts the count), so a slow phase shows where it is.
set -eu
stamp=target/.make-test-began
mkdir -p target
now=$(date +%s)
case "${1:-}" in
  begin) echo "$now" > "$stamp"; echo "make test: begins at $(date +%T)" ;;
  end)
    if [ -f "$stamp" ]; then
      s=$(( now - $(cat "$stamp") ))
      echo "make test: done at $(date +%T), $((s / 60)) min $((s % 60)) s in all"
      rm -f "$stamp"
    fi ;;
  *)
    if [ -f "$stamp" ]; then
      s=$(( now - $(cat "$stamp") ))
      echo "phase [$(date +%T), +$((s / 60)):$(printf %02d $((s % 60)))] $*"
    else
      echo "phase [$(date +%T)] $*"
    fi ;;
esac
