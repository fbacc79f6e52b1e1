#!/usr/bin/env bash
# Fuzz the scenario parser with cargo-fuzz (libFuzzer) for SECONDS (default 60).
#   fuzz/run.sh [SECONDS] [extra libFuzzer flags...]
# Needs the nightly toolchain (`rustup toolchain install nightly`); installs cargo-fuzz if
# missing. The corpus (fuzz/corpus/scenario_parse) is seeded from examples/*.toml and
# grows between runs; a crash or a slow input is written to fuzz/artifacts/scenario_parse/
# and replayed with `cargo +nightly fuzz run scenario_parse fuzz/artifacts/scenario_parse/<file>`.
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
shift || true
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi
corpus=fuzz/corpus/scenario_parse
mkdir -p "$corpus"
for f in examples/*.toml; do
    [ -e "$corpus/$(basename "$f")" ] || cp "$f" "$corpus/"
done
# -timeout: one input taking over 2 s is reported as a hang; -max_len: scenario files are
# a few kB, leave room for growth.
exec cargo +nightly fuzz run scenario_parse "$corpus" -- \
    -max_total_time="$secs" -timeout=2 -max_len=16384 \
    -dict=fuzz/scenario.dict -print_final_stats=1 "$@"
