#!/usr/bin/env bash
# with_vcan_test.sh WITH_VCAN RESULT_DIR: the runner's own contract. COMMAND's exit code,
# environment and working directory come through; a nested run uses the interfaces directly
# (the guest's kernel has vcan) and deletes the ones it made; --ifaces brings up every interface
# it lists, in the guest and directly; a hung COMMAND ends in 124 at the timeout; usage errors
# are 2.
set -uo pipefail
with_vcan=$1
results=$2
mkdir -p "$results"
failures=0

expect() {  # expect STATUS WHAT COMMAND...: COMMAND's exit status must be STATUS
  local want=$1 what=$2 got
  shift 2
  "$@" >"$results/last.out" 2>&1
  got=$?
  if ((got == want)); then
    echo "ok     $what"
  else
    echo "FAILED $what: exit status $got, expected $want"
    sed 's/^/       | /' "$results/last.out"
    failures=$((failures + 1))
  fi
}

workdir=$results/workdir
mkdir -p "$workdir"
cd "$workdir" || exit 1

export WITH_VCAN_TEST_VALUE='two words and a $ sign'
# shellcheck disable=SC2016  # expanded by the inner shell
expect 3 "exit code, environment and working directory come through" \
  "$with_vcan" "$results/exit" -- sh -c \
  '[ "$WITH_VCAN_TEST_VALUE" = "two words and a \$ sign" ] && [ "$PWD" = "$1" ] || exit 9; exit 3' \
  sh "$workdir"
grep -q '^3$' "$results/exit/exit-code" || { echo "FAILED exit-code file"; failures=$((failures + 1)); }

# shellcheck disable=SC2016
expect 0 "a nested run makes vcan5 directly and deletes it afterwards" \
  "$with_vcan" "$results/nested" -- sh -c \
  '"$1" --ifaces vcan5 "$2" -- ip -details link show dev vcan5 | grep -qw vcan &&
   grep -q "^mode direct" "$2/timing" && ! ip link show dev vcan5 2>/dev/null' \
  sh "$with_vcan" "$results/nested/inner"

# Every listed interface is a vcan interface and up, in the guest (or here, where the kernel has
# vcan) and in a nested run, which makes them directly and deletes them all afterwards.
# shellcheck disable=SC2016
vcan_up='for i in "$@"; do ip -details link show dev "$i" | grep -qw vcan &&
  ip link show dev "$i" | grep -qE "<([A-Z_]+,)*UP[,>]" || exit 1; done'
expect 0 "--ifaces vcan0,vcan1: both up" \
  "$with_vcan" --ifaces vcan0,vcan1 "$results/two" -- sh -c "$vcan_up" sh vcan0 vcan1
# shellcheck disable=SC2016
expect 0 "a nested run with --ifaces vcan6,vcan7 makes both directly and deletes them afterwards" \
  "$with_vcan" "$results/nested-two" -- sh -c \
  '"$1" --ifaces vcan6,vcan7 "$2" -- sh -c "$3" sh vcan6 vcan7 && grep -q "^mode direct" "$2/timing" &&
   ! ip link show dev vcan6 2>/dev/null && ! ip link show dev vcan7 2>/dev/null' \
  sh "$with_vcan" "$results/nested-two/inner" "$vcan_up"

expect 124 "a command that hangs is stopped at the timeout" \
  "$with_vcan" --timeout 8 "$results/hang" -- sleep 600

expect 2 "usage error: no command" "$with_vcan" "$results/usage"
expect 2 "usage error: bad interface name" "$with_vcan" --ifaces 'vcan 0' "$results/usage" -- true

echo "$((7 - failures)) passed, $failures failed"
((failures == 0))
