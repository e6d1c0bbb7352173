#include "slv/protocol/profile_packet.hpp"

#include "slv/protocol/byte_io.hpp"

namespace slv::protocol {

namespace {

constexpr std::int32_t kMaxCentreQ8 = std::int32_t{image::kMaxHeight} * 256;  // exclusive
constexpr std::int32_t kMaxStep = 127;

bool has_centre(stripe::ColumnClass c) { return c == stripe::ColumnClass::Seabed || c == stripe::ColumnClass::Pipe; }

}  // namespace

PayloadResult encode_profile_payload(std::uint32_t frame_sequence, std::uint8_t laser, stripe::StripeStatus stripe_status,
                                     const ProfileColumns& columns, std::span<std::uint8_t> out) {
    const std::size_t width = columns.centre_v_q8.size();
    if (width > image::kMaxWidth || columns.column_class.size() != width || columns.peak.size() != width) {
        return {PayloadStatus::BadValue, "profile width", 0};
    }
    if (laser > 1) return {PayloadStatus::BadValue, "laser", 0};
    if (stripe_status > stripe::StripeStatus::PipeFound) return {PayloadStatus::BadValue, "stripe_status", 0};
    for (std::size_t u = 0; u < width; ++u) {
        const stripe::ColumnClass c = columns.column_class[u];
        if (c == stripe::ColumnClass::None) continue;
        if (!has_centre(c)) return {PayloadStatus::BadValue, "column_class", 0};
        if (columns.centre_v_q8[u] < 0 || columns.centre_v_q8[u] >= kMaxCentreQ8) return {PayloadStatus::BadValue, "centre_v_q8", 0};
    }
    ByteWriter w(out);
    w.u32(frame_sequence);
    w.u8(laser);
    w.u8(static_cast<std::uint8_t>(stripe_status));
    w.u16(0);  // run count, written at the end
    std::uint16_t runs = 0;
    std::size_t u = 0;
    while (u < width) {
        const stripe::ColumnClass c = columns.column_class[u];
        if (c == stripe::ColumnClass::None) {
            ++u;
            continue;
        }
        // The run: as many following columns as share the class and stay within one step.
        std::size_t end = u + 1;
        std::int32_t previous = quantise_centre_q7(columns.centre_v_q8[u]);
        while (end < width && end - u < kProfileMaxRunColumns && columns.column_class[end] == c) {
            const std::int32_t next = quantise_centre_q7(columns.centre_v_q8[end]);
            if (next - previous > kMaxStep || previous - next > kMaxStep) break;
            previous = next;
            ++end;
        }
        w.u16(static_cast<std::uint16_t>(u));
        w.u8(static_cast<std::uint8_t>(end - u));
        w.u8(static_cast<std::uint8_t>(c));
        previous = quantise_centre_q7(columns.centre_v_q8[u]);
        w.u24(static_cast<std::uint32_t>(previous));
        w.u8(columns.peak[u]);
        for (std::size_t k = u + 1; k < end; ++k) {
            const std::int32_t next = quantise_centre_q7(columns.centre_v_q8[k]);
            w.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(next - previous)));
            w.u8(columns.peak[k]);
            previous = next;
        }
        ++runs;
        u = end;
    }
    if (w.overflow()) return {PayloadStatus::TooLarge, "profile runs", 0};
    out[6] = static_cast<std::uint8_t>(runs);
    out[7] = static_cast<std::uint8_t>(runs >> 8);
    return {PayloadStatus::Ok, nullptr, w.size()};
}

PayloadResult encode_profile_payload(std::uint32_t frame_sequence, std::uint8_t laser, const stripe::StripeProfile& profile,
                                     std::uint16_t width, std::span<std::uint8_t> out) {
    if (width > image::kMaxWidth) return {PayloadStatus::BadValue, "profile width", 0};
    const ProfileColumns columns{std::span(profile.centre_v_q8).first(width), std::span(profile.column_class).first(width),
                                 std::span(profile.peak).first(width)};
    return encode_profile_payload(frame_sequence, laser, profile.status, columns, out);
}

PayloadResult encode_profile_payload(const ProfilePacket& packet, std::span<std::uint8_t> out) {
    const ProfileColumns columns{packet.centre_v_q8, packet.column_class, packet.peak};
    return encode_profile_payload(packet.frame_sequence, packet.laser, packet.stripe_status, columns, out);
}

PayloadResult decode_profile_payload(std::span<const std::uint8_t> payload, ProfilePacket& packet) {
    if (payload.size() < kProfileHeaderSize) return {PayloadStatus::TooShort, "profile header", 0};
    ByteReader r(payload);
    packet = ProfilePacket{};
    packet.frame_sequence = r.u32();
    packet.laser = r.u8();
    const std::uint8_t status = r.u8();
    const std::uint16_t runs = r.u16();
    if (packet.laser > 1) return {PayloadStatus::BadValue, "laser", 0};
    if (status > static_cast<std::uint8_t>(stripe::StripeStatus::PipeFound)) return {PayloadStatus::BadValue, "stripe_status", 0};
    packet.stripe_status = static_cast<stripe::StripeStatus>(status);
    std::size_t next_free = 0;  // the first column a run may start at
    for (std::uint16_t run = 0; run < runs; ++run) {
        if (r.remaining() < kProfileRunHeaderSize) return {PayloadStatus::TooShort, "profile run", 0};
        const std::uint16_t first = r.u16();
        const std::uint8_t count = r.u8();
        const std::uint8_t c = r.u8();
        std::int32_t v_q7 = static_cast<std::int32_t>(r.u24());
        if (count == 0) return {PayloadStatus::BadValue, "run columns", 0};
        if (!has_centre(static_cast<stripe::ColumnClass>(c))) return {PayloadStatus::BadValue, "run class", 0};
        if (first < next_free) return {PayloadStatus::Inconsistent, "run first_column (overlaps or out of order)", 0};
        if (std::size_t{first} + count > image::kMaxWidth) return {PayloadStatus::Inconsistent, "run columns (past the image)", 0};
        if (r.remaining() < 1 + 2 * (std::size_t{count} - 1)) return {PayloadStatus::TooShort, "profile run columns", 0};
        for (std::size_t k = 0; k < count; ++k) {
            if (k > 0) v_q7 += static_cast<std::int8_t>(r.u8());
            if (v_q7 < 0 || v_q7 > kMaxCentreQ7) return {PayloadStatus::BadValue, "run centre", 0};
            const std::size_t u = first + k;
            packet.centre_v_q8[u] = restore_centre_q8(v_q7);
            packet.column_class[u] = static_cast<stripe::ColumnClass>(c);
            packet.peak[u] = r.u8();
        }
        next_free = std::size_t{first} + count;
    }
    return {PayloadStatus::Ok, nullptr, r.position()};
}

}  // namespace slv::protocol
