#!/usr/bin/env bash
# cli_expect_fail.sh PATTERN COMMAND...: passes when COMMAND exits non-zero,
# without a crash (a signal), and prints a line matching PATTERN (grep -E)
# on stderr. CTest's PASS_REGULAR_EXPRESSION alone ignores the exit code.
pattern=$1
shift
err=$("$@" 2>&1 >/dev/null)
status=$?
if [[ $status -eq 0 ]]; then
  echo "expected a failure, but '$*' exited 0" >&2
  exit 1
fi
if [[ $status -ge 128 ]]; then
  echo "'$*' died of signal $((status - 128)):" >&2
  echo "$err" >&2
  exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$err"; then
  echo "'$*' exited $status but its message did not match '$pattern':" >&2
  echo "$err" >&2
  exit 1
fi
echo "ok: exit $status: $err"
