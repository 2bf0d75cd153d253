# lib.sh: sourced by the HIL scripts (tests/hil/*.sh), which run through with-vcan: the count of
# failed checks, the bus log (start, stop) and the wait for the move to be under way, in one place.
# shellcheck shell=bash

# fail WHAT...: prints "FAILED WHAT" and counts it in $failures; a script ends with
# `exit $((failures > 0))`.
failures=0
fail() { echo "FAILED $*"; failures=$((failures + 1)); }

# start_candump LOG "IFACE..." [CANDUMP_OPTION...]: candump -L of the listed interfaces (one log,
# each line names its interface) in the background, its pid in $candump_pid, LOG in $candump_log.
# Returns once the kernel lists candump's receiver on every interface: a frame sent before would
# be missed. A receiver is counted as a new line for the interface in /proc/net/can/rcvlist_all
# (candump without filters listens to all; drives and masters filter, so they are not listed
# there), so other listeners already present do not fool the wait. Gives up after 5 s with
# status 1.
start_candump() {
  local log=$1 iface
  local -a ifaces
  read -ra ifaces <<<"$2"
  shift 2
  local -A receivers_before
  for iface in "${ifaces[@]}"; do receivers_before[$iface]=$(rx_all_receivers "$iface"); done
  candump -L "$@" "${ifaces[@]}" >"$log" &
  candump_pid=$! candump_log=$log
  for _ in $(seq 500); do
    local waiting=0
    for iface in "${ifaces[@]}"; do
      (($(rx_all_receivers "$iface") > ${receivers_before[$iface]})) || waiting=1
    done
    ((waiting)) || return 0
    sleep 0.01
  done
  echo "FAILED candump did not start listening on ${ifaces[*]} within 5 s" >&2
  return 1
}

# rx_all_receivers IFACE: how many unfiltered CAN receivers the kernel lists on IFACE.
rx_all_receivers() {
  grep -cE "^ +$1 " /proc/net/can/rcvlist_all || true
}

# stop_candump: ends the candump of start_candump once its log has stopped growing (up to 10 s):
# the guest's candump lags the bus, and the frames of the run's last moments are often the ones
# a test judges.
stop_candump() {
  local before=-1 now
  for _ in $(seq 50); do
    now=$(stat -c %s "$candump_log")
    [ "$now" -eq "$before" ] && break
    before=$now
    sleep 0.2
  done
  kill -TERM "$candump_pid" 2>/dev/null
  wait "$candump_pid" 2>/dev/null
}

# mid_motion CANDUMP_LOG [IFACE]: returns once 300 RPDO1 of node 1 (the default mapping's
# 201#0F00TTTT) with torque have gone out on IFACE (default vcan0): the paper's move, 1000 ticks
# long, is under way. Counted on the bus, not timed: a loaded guest runs slowly. Gives up with
# status 1 after 60 s (the run ended before, or never started).
mid_motion() {
  local deadline=$((SECONDS + 60))
  while ((SECONDS < deadline)); do
    [ "$(awk -v iface="${2:-vcan0}" '$2 == iface && $3 ~ /^201#0F00/ && $3 != "201#0F000000"' "$1" |
      wc -l)" -ge 300 ] && return 0
    sleep 0.01
  done
  return 1
}

# read_positions SIMDRIVE_CONFIG: one SDO read of position actual (0x6064) to each node of the
# config (its nodes name their interfaces: `{interface: IF, node_id: N, ...}`), by cansend; the
# answers are for the bus log.
read_positions() {
  local iface id
  while read -r iface id; do
    cansend "$iface" "$(printf '%03X' $((0x600 + id)))#4064600000000000"
  done < <(sed -nE 's/.*\{interface: *([a-z0-9]+), *node_id: *([0-9]+).*/\1 \2/p' "$1")
}
