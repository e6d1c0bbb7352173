#!/usr/bin/env bash
# A stuck loop: a 300 ms stall injected into frame 1's feature stage with a 100 ms watchdog. The
# CMSDK watchdog's interrupt (the NMI) must count the expiry in telemetry, report it and stop the
# run with status 3; without the stall the same run ends normally.
source "$(dirname "$0")/common.sh"
frame="$SLV_GOLDEN_DIR/one_stripe.expected"
run_image none "$SLV_FIRMWARE_ELF" run --period 30000 --watchdog 100000 "$frame" "$frame" "$frame" 2>"$work/calm"
calm_status=$?
run_image none "$SLV_FIRMWARE_ELF" run --period 30000 --watchdog 100000 --stall features 1 300000 "$frame" "$frame" "$frame" \
  2>"$work/stuck"
stuck_status=$?
echo "== without a stall"; cat "$work/calm"
echo "== with a 300 ms stall"; cat "$work/stuck"
check "without the stall: exit 0, no expiry" test "$calm_status" -eq 0
check "without the stall: telemetry watchdog_expiries 0" grep -q "^telemetry watchdog_expiries 0$" "$work/calm"
check "stuck: exit status 3" test "$stuck_status" -eq 3
check "stuck: the watchdog's report" grep -q "WATCHDOG: frame loop stuck, no kick within 100000 us" "$work/stuck"
check "stuck: telemetry watchdog_expiries 1" grep -q "^telemetry watchdog_expiries 1$" "$work/stuck"
check "stuck: frame 0 was emitted before" grep -q "^telemetry frames_emitted 1$" "$work/stuck"
exit $((failures > 0))
