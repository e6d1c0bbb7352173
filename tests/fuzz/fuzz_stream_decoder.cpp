// libFuzzer target: the SDK's decoder of the device stream (sdk/device/stream_decoder.hpp) fed
// arbitrary bytes in pieces, with time syncs noted as sent so that replies reach the clock mapper.
// The first byte sets the piece size; the rest is the stream. Every accepted byte and record must
// add up: the records taken equal the decoder's counts, the bytes fed its bytes_in, and no more
// bytes are skipped than were fed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>

#include "slv/device/stream_decoder.hpp"

namespace {

void check(bool ok) {
    if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::size_t piece = std::size_t{data[0]} + 1;
    const std::span<const std::uint8_t> stream(data + 1, size - 1);
    slv::device::StreamDecoder decoder;
    for (std::uint32_t k = 0; k < 4; ++k) decoder.time_sync_sent(k, 1'767'225'600'000'000 + std::int64_t{k} * 300'000);
    std::size_t records = 0;
    std::int64_t host_us = 1'767'225'600'000'000;
    for (std::size_t at = 0; at < stream.size(); at += piece) {
        decoder.feed(stream.subspan(at, std::min(piece, stream.size() - at)), host_us);
        host_us += 1'000;
        for (const auto& record : decoder.take()) {
            ++records;
            if (const auto* f = std::get_if<slv::device::FeatureRecord>(&record)) {
                (void)f->exposure_host_us;
            }
        }
    }
    decoder.finish();
    records += decoder.take().size();
    const slv::device::DecoderCounters& c = decoder.counters();
    check(c.bytes_in == stream.size());
    check(c.bytes_skipped <= c.bytes_in);
    check(records == c.features + c.profiles + c.telemetry + c.replies);
    if (decoder.last_refusal()) (void)decoder.last_refusal()->what;
    return 0;
}
