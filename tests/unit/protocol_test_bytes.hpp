#pragma once
// Test aids for the packet protocol: a seeded random source that is the same on the host and the
// target, and a parser run that collects what it accepted.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "slv/protocol/framing.hpp"
#include "slv/protocol/packet_parser.hpp"

namespace slv::test::protocol {

// splitmix64: small, seeded, identical everywhere.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
    std::uint8_t byte() { return static_cast<std::uint8_t>(next()); }

private:
    std::uint64_t state_;
};

struct Received {
    std::uint8_t type;
    std::uint32_t sequence;
    std::vector<std::uint8_t> payload;
};

inline std::vector<std::uint8_t> frame_of(std::uint8_t type, std::uint32_t sequence, std::span<const std::uint8_t> payload) {
    std::vector<std::uint8_t> out(slv::protocol::kFrameOverhead + payload.size());
    const auto result = slv::protocol::encode_frame(type, sequence, payload, out);
    out.resize(result.size);
    return out;
}

inline void collect(slv::protocol::PacketParser& parser, std::span<const std::uint8_t> bytes, std::vector<Received>& out) {
    parser.feed(bytes, [&](const slv::protocol::Packet& p) {
        out.push_back(Received{p.header.type, p.header.sequence, {p.payload.begin(), p.payload.end()}});
    });
}

}  // namespace slv::test::protocol
