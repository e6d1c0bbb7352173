#!/usr/bin/perl
# The protocol's framing (docs/protocol.md) for the image's shell tests, with zlib's CRC-32 (the
# product's CRC-32: the same check value 0xCBF43926 for "123456789").
#   packets.pl frame <type> <sequence> [hex payload]   writes one frame to stdout
#   packets.pl walk <file>                             one line a frame: type seq length payload-hex;
#                                                      exit 1 on a byte that is not a valid frame
use strict;
use warnings;
use Compress::Zlib qw(crc32);
binmode STDOUT;
my $mode = shift // '';
if ($mode eq 'frame') {
    my ($type, $sequence, $hex) = (hex(shift), shift, shift // '');
    my $payload = pack('H*', $hex);
    my $head = pack('CCCCvV', 0xA5, 0x5A, 1, $type, length($payload), $sequence);
    print $head, $payload, pack('V', crc32($head . $payload));
    exit 0;
}
if ($mode eq 'walk') {
    open(my $f, '<:raw', shift) or die "cannot open: $!";
    local $/;
    my $bytes = <$f>;
    my $at = 0;
    while ($at < length($bytes)) {
        my ($s0, $s1, $version, $type, $length, $sequence) = unpack('CCCCvV', substr($bytes, $at, 10));
        die "no frame at byte $at\n" unless defined $sequence && $s0 == 0xA5 && $s1 == 0x5A && $version == 1;
        my $frame = substr($bytes, $at, 10 + $length);
        my $crc = unpack('V', substr($bytes, $at + 10 + $length, 4) // '');
        die "bad CRC at byte $at\n" unless defined $crc && $crc == crc32($frame);
        printf "%02x %u %u %s\n", $type, $sequence, $length, unpack('H*', substr($frame, 10));
        $at += 14 + $length;
    }
    exit 0;
}
die "usage: packets.pl frame <type> <sequence> [hex] | walk <file>\n";
