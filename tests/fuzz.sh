#!/usr/bin/env bash
# Fuzzes ride's two parsers (the TOML model file and the measured-profile CSV) for a bounded time
# each. Not part of CI. Usage: tests/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
#
# With a nightly toolchain and cargo-fuzz (`rustup toolchain install nightly`,
# `cargo install cargo-fuzz`) it runs the libFuzzer targets in fuzz/ (their own workspace),
# starting from fuzz/seeds/<target> and keeping what they find in fuzz/corpus/<target>; a crash
# is saved in fuzz/artifacts/<target>/ and reported at the end. Without them it says what is
# missing and runs the same checks (fuzz/src/checks.rs) on stable through tests/parsers.rs, with
# many more proptest cases than the test suite uses.
set -uo pipefail
cd "$(dirname "$0")/.."
secs="${1:-60}"
targets=(model_file profile_csv)

missing=()
cargo +nightly --version >/dev/null 2>&1 || missing+=("a nightly toolchain (rustup toolchain install nightly)")
cargo fuzz --version >/dev/null 2>&1 || missing+=("cargo-fuzz (cargo install cargo-fuzz)")

if [ ${#missing[@]} -gt 0 ]; then
    echo "tests/fuzz.sh: cargo-fuzz cannot run here; missing: ${missing[*]}."
    echo "tests/fuzz.sh: running the same checks on stable instead (tests/parsers.rs, proptest)."
    cases=$(( secs * 2000 ))
    PROPTEST_CASES="$cases" PROPTEST_SEED="$(date +%s)" cargo test --release --test parsers
    exit $?
fi

failed=()
for t in "${targets[@]}"; do
    echo "tests/fuzz.sh: fuzzing $t for $secs s"
    mkdir -p "fuzz/corpus/$t"
    if ! (cd fuzz && cargo +nightly fuzz run "$t" "corpus/$t" "seeds/$t" -- \
            -max_total_time="$secs" -max_len=8192 -print_final_stats=1); then
        failed+=("$t")
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "tests/fuzz.sh: crashes in ${failed[*]}; inputs in fuzz/artifacts/ (reproduce with"
    echo "  cd fuzz && cargo +nightly fuzz run TARGET artifacts/TARGET/crash-...)"
    exit 1
fi
echo "tests/fuzz.sh: no crash in ${targets[*]} ($secs s each)"
