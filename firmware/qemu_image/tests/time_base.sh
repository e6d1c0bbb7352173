#!/usr/bin/env bash
# The 64-bit microsecond clock (timer 0, 100 us periods for the test) read for 40 rounds, every
# other one with interrupts masked across a reload: it never goes backwards, counts >= 100
# periods, takes timer 0's interrupt at least every other period, and stays within 2 us of timer 1
# counting raw 25 MHz ticks.
source "$(dirname "$0")/common.sh"
run_image none "$SLV_FIRMWARE_ELF" time-base 2>"$work/stderr"
status=$?
cat "$work/stderr"
check "the image exits 0 (its own checks passed)" test "$status" -eq 0
check "it reports reads and no step backwards" grep -Eq "^time-base reads [1-9][0-9]* backwards 0 periods [1-9][0-9]{2,}" "$work/stderr"
check "timer 0's interrupt (IRQ 8) was taken" grep -Eq "^time-base interrupts [1-9][0-9]{2,}$" "$work/stderr"
exit $((failures > 0))
