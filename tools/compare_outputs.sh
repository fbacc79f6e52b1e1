#!/usr/bin/env bash
# Byte comparison of two hugoniot binaries (docs/developer-guide.md, "No bit changes"):
# every example in examples/ at a tenth of its end time, in double and in mixed precision,
# run with OLD and with NEW on THREADS threads into WORK/old and WORK/new; then every output
# file is compared byte for byte (summary.json aside, its wall-clock figures differ) by
# tools/compare_outputs.py. OLD's outputs are kept and reused.
#   tools/compare_outputs.sh OLD NEW WORK [THREADS]
set -uo pipefail
OLD=$1; NEW=$2; W=$3; J=${4:-1}
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$W/scen"
for f in "$ROOT"/examples/*.toml; do
  b=$(basename "$f" .toml)
  python3 - "$f" "$W/scen/${b}_double.toml" "$W/scen/${b}_mixed.toml" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
s = re.sub(r'(?m)^(end\s*=\s*)([0-9.eE+-]+)', lambda m: "%s%.6e" % (m.group(1), float(m.group(2)) * 0.1), s, count=1)
open(sys.argv[2], 'w').write(s)
if '[sph]\n' in s and 'precision' not in s:
    open(sys.argv[3], 'w').write(s.replace('[sph]\n', '[sph]\nprecision = "mixed"\n', 1))
PY
done
for s in "$W"/scen/*.toml; do
  b=$(basename "$s" .toml)
  [ -d "$W/old/$b" ] || "$OLD" run -q -j "$J" "$s" --output "$W/old/$b" >/dev/null 2>"$W/old_$b.err" || echo "old: $b: $(tail -1 "$W/old_$b.err")"
  rm -rf "$W/new/$b"
  "$NEW" run -q -j "$J" "$s" --output "$W/new/$b" >/dev/null 2>"$W/new_$b.err" || echo "new: $b: $(tail -1 "$W/new_$b.err")"
done
python3 "$ROOT/tools/compare_outputs.py" "$W/old" "$W/new"
