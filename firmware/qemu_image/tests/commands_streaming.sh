#!/usr/bin/env bash
# Commands while the stream runs: the image takes StartStreaming (features and profiles) before its
# frames, then streams 60 frames (the five of stream.sh, twelve times). Once UART0 has carried the
# first frame's packets, the host sends GetDeviceInfo, then StopStreaming. Both must be answered
# while frames are still coming (after at least one feature packet), the replies in order; no
# feature or profile packet may follow StopStreaming's reply; the packets' sequence numbers run on
# without a gap; every frame is still taken by the loop (frames_seen 60).
source "$(dirname "$0")/common.sh"
packets=$(dirname "$0")/packets.pl
base=(straight_pipe_noisy yawed_pipe_rolled pipe_at_left_edge no_pipe_snow one_stripe)
# Short relative names (the image runs in $work): the command line the image takes is 1 KiB.
paths=()
for k in "${!base[@]}"; do ln -s "$SLV_GOLDEN_DIR/${base[$k]}.pgm" "$work/$k.pgm"; done
for ((r = 0; r < 12; r++)); do
  for k in "${!base[@]}"; do paths+=("$k.pgm"); done
done
perl "$packets" frame 47 0 03 >"$work/start.bin"  # StartStreaming: features and profiles
{
  perl "$packets" frame 40 1    # GetDeviceInfo
  perl "$packets" frame 48 2    # StopStreaming
} >"$work/during.bin"
mkfifo "$work/uart.in" "$work/uart.out"
cat "$work/uart.out" >"$work/uart.bin" &
reader=$!
{
  cat "$work/start.bin"
  # The first frame's packets out (its feature packet and two profiles, some KB): then the rest.
  for ((t = 0; t < 600; t++)); do
    [ "$(stat -c %s "$work/uart.bin" 2>/dev/null || echo 0)" -gt 2000 ] && break
    sleep 0.05
  done
  cat "$work/during.bin"
  exec sleep 60
} >"$work/uart.in" &
writer=$!
cd "$work" || exit 1
run_image chardev:uart0 -q -chardev -q "pipe,id=uart0,path=$work/uart" "$SLV_FIRMWARE_ELF" stream --commands 1 --telemetry 0 \
  --stamp 1000000000000 11111 2000 "$SLV_GOLDEN_DIR/straight_pipe_noisy.expected" "${paths[@]}" 2>"$work/stderr"
status=$?
grep -E "^(telemetry frames|commands|packets|stream|slv_firmware)" "$work/stderr" || cat "$work/stderr"
kill $writer 2>/dev/null
wait $reader
perl "$packets" walk "$work/uart.bin" >"$work/out.txt"
walked=$?
types=$(awk '{ printf "%s ", $1 }' "$work/out.txt")
echo "types: $(echo "$types" | tr ' ' '\n' | uniq -c | awk '{ printf "%s x%s, ", $2, $1 }')"
check "the image exits 0" test "$status" -eq 0
check "UART0 out is whole frames with good CRCs" test "$walked" -eq 0
check "StartStreaming answered first" test "$(awk 'NR == 1 { print $1 }' "$work/out.txt")" = 67
line_info=$(awk '$1 == "60" { print NR; exit }' "$work/out.txt")
line_stop=$(awk '$1 == "68" { print NR; exit }' "$work/out.txt")
check "GetDeviceInfo and StopStreaming answered, in that order" test -n "$line_info" -a -n "$line_stop" -a "${line_info:-0}" -lt "${line_stop:-0}"
check "both answered while streaming: a feature packet before GetDeviceInfo's reply" \
  bash -c "awk 'NR < ${line_info:-0} && \$1 == \"01\"' '$work/out.txt' | grep -q ."
check "no feature or profile packet after StopStreaming's reply" \
  bash -c "! awk 'NR > ${line_stop:-0} && (\$1 == \"01\" || \$1 == \"02\")' '$work/out.txt' | grep -q ."
check "sequence numbers 0, 1, 2, ... without a gap" \
  test "$(awk '{ if ($2 != NR - 1) bad = 1 } END { print bad + 0 }' "$work/out.txt")" = 0
check "every frame taken by the loop" grep -q "^telemetry frames_seen 60$" "$work/stderr"
check "3 commands handled, none refused, no byte skipped" \
  grep -q "^commands handled 3 not_commands 0 replies_refused 0 reconfigure_failed 0 rx_bytes_skipped 0$" "$work/stderr"
exit $((failures > 0))
