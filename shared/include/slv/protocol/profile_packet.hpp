#pragma once
// The profile packet (type 0x02): one per frame and laser, the sub-pixel centre of every column
// that has one, with its surface class and peak gray value. Payload, version 1 (little endian):
//   offset size  field
//   0      4     frame_sequence   u32  the feature packet's frame number
//   4      1     laser            u8   0: laser 1, 1: laser 2
//   5      1     stripe_status    u8   stripe::StripeStatus
//   6      2     run_count        u16
//   8      ...   run_count runs, in increasing column order, not overlapping:
//                  0  2  first_column  u16  < image::kMaxWidth
//                  2  1  columns       u8   1..255, all consecutive, all of one class
//                  3  1  class         u8   stripe::ColumnClass Seabed (1) or Pipe (2)
//                  4  3  first centre  u24  row, px Q17.7 (1/128 px), <= kMaxCentreQ7
//                  7  1  first peak    u8
//                  then columns - 1 pairs: centre change from the previous column i8 (px Q0.7),
//                  peak u8
// Quantisation: a Q23.8 centre v8 (>= 0) is sent as round(v8 / 2) in 1/128 px, half up; the
// decoder gives v8' = 2 x that. |v8' - v8| <= 1/256 px, RMS 0.0028 px for uniform fractions
// (docs/protocol.md; measured on real extraction output in tests/unit/test_protocol_packets.cpp).
// A run ends where the next column has no centre, another class, a change beyond +-127/128 px or
// the run has 255 columns. Runs keep an exact absolute start, so errors never accumulate.
#include <array>
#include <cstdint>
#include <span>

#include "slv/image/image_view.hpp"
#include "slv/protocol/framing.hpp"
#include "slv/stripe/result.hpp"

namespace slv::protocol {

inline constexpr std::size_t kProfileHeaderSize = 8;
inline constexpr std::size_t kProfileRunHeaderSize = 8;
inline constexpr std::size_t kProfileMaxRunColumns = 255;
// Every column its own run: the largest payload a profile can need.
inline constexpr std::size_t kProfileMaxPayloadSize = kProfileHeaderSize + std::size_t{image::kMaxWidth} * kProfileRunHeaderSize;
static_assert(kProfileMaxPayloadSize <= kMaxPayloadSize, "a full profile must fit one frame");

// One laser's profile as the packet carries it; centres as the decoder restores them (Q23.8,
// even values), columns without a centre ColumnClass::None with centre and peak 0.
struct ProfilePacket {
    std::uint32_t frame_sequence = 0;
    std::uint8_t laser = 0;
    stripe::StripeStatus stripe_status = stripe::StripeStatus::NotFound;
    std::array<std::int32_t, image::kMaxWidth> centre_v_q8{};
    std::array<stripe::ColumnClass, image::kMaxWidth> column_class{};
    std::array<std::uint8_t, image::kMaxWidth> peak{};

    friend bool operator==(const ProfilePacket&, const ProfilePacket&) = default;
};

// The columns to send: spans of `width` entries (width <= image::kMaxWidth).
struct ProfileColumns {
    std::span<const std::int32_t> centre_v_q8;
    std::span<const stripe::ColumnClass> column_class;
    std::span<const std::uint8_t> peak;
};

// Encodes the columns 0 .. width - 1. Refuses a centre outside [0, 1024) px of a column with a
// class, an unknown class, a laser over 1 (field named), and output shorter than the runs.
[[nodiscard]] PayloadResult encode_profile_payload(std::uint32_t frame_sequence, std::uint8_t laser, stripe::StripeStatus stripe_status,
                                                   const ProfileColumns& columns, std::span<std::uint8_t> out);

// A profile packet's payload from the extractor's profile of laser `laser` (0, 1) of a frame
// `width` columns wide: the bytes the device sends.
[[nodiscard]] PayloadResult encode_profile_payload(std::uint32_t frame_sequence, std::uint8_t laser, const stripe::StripeProfile& profile,
                                                   std::uint16_t width, std::span<std::uint8_t> out);
// The same from a decoded packet (its own columns, all kMaxWidth of them).
[[nodiscard]] PayloadResult encode_profile_payload(const ProfilePacket& packet, std::span<std::uint8_t> out);

// On a refusal `packet` holds what was read before the fault: use it only when Ok.
[[nodiscard]] PayloadResult decode_profile_payload(std::span<const std::uint8_t> payload, ProfilePacket& packet);

// Q23.8 -> the packet's 1/128 px and back. The last half step below 1024 px rounds down, so that
// every restored centre is < 1024 px again.
inline constexpr std::int32_t kMaxCentreQ7 = std::int32_t{image::kMaxHeight} * 128 - 1;
[[nodiscard]] constexpr std::int32_t quantise_centre_q7(std::int32_t v_q8) {
    const std::int32_t q = (v_q8 + 1) >> 1;
    return q > kMaxCentreQ7 ? kMaxCentreQ7 : q;
}
[[nodiscard]] constexpr std::int32_t restore_centre_q8(std::int32_t v_q7) { return v_q7 * 2; }

}  // namespace slv::protocol
