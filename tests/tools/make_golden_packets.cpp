// Writes the golden packets of protocol version 1 in tests/golden/protocol/: for each case of
// tests/unit/protocol_golden.hpp the frames the sensor sends (from the host build's extraction of
// the golden frame), a telemetry frame, and manifest.txt (file, bytes, each frame's size). Run
// only when version 1's bytes are meant to change (they must not, once released: docs/protocol.md).
// Usage: slv_make_golden_packets <golden dir> <reference dir>
#include <cstdio>
#include <memory>
#include <string>

#include "../unit/protocol_golden.hpp"

using namespace slv;

namespace {

bool write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return false;
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s <golden dir> <reference dir>\n", argv[0]);
        return 2;
    }
    const std::string golden = argv[1];
    const std::string out_dir = golden + "/protocol";
    auto extractor = std::make_unique<stripe::StripeExtractor>();
    auto tables = std::make_unique<triangulation::CompactSheetTable[]>(2);
    features::FeatureCheck check;
    std::string manifest = "# protocol version 1 golden packets: file bytes feature_frame profile1_frame profile2_frame\n";
    for (int i = 0; i < test::protocol_golden::kCaseCount; ++i) {
        const std::string name = test::protocol_golden::kCases[i];
        test::protocol_golden::CasePackets packets;
        const std::string error = test::protocol_golden::case_packets(golden, argv[2], name, static_cast<std::uint32_t>(i), *extractor,
                                                                      tables.get(), check, packets);
        if (!error.empty()) {
            std::fprintf(stderr, "%s\n", error.c_str());
            return 1;
        }
        if (!write_file(out_dir + "/" + name + ".bin", packets.frames)) {
            std::fprintf(stderr, "cannot write %s/%s.bin\n", out_dir.c_str(), name.c_str());
            return 1;
        }
        manifest += name + ".bin " + std::to_string(packets.frames.size()) + " " + std::to_string(packets.feature_frame_size) + " " +
                    std::to_string(packets.profile_frame_size[0]) + " " + std::to_string(packets.profile_frame_size[1]) + "\n";
        std::printf("%-45s width %u feature %zu profiles %zu %zu bytes\n", name.c_str(), packets.width, packets.feature_frame_size,
                    packets.profile_frame_size[0], packets.profile_frame_size[1]);
    }
    // The firmware stream mode's expected UART bytes (firmware/qemu_image/tests/stream.sh).
    {
        namespace pg = test::protocol_golden;
        std::vector<std::uint8_t> stream;
        std::string error = pg::configure_stream(golden, *extractor, tables.get());
        features::FeatureCheck stream_check;
        for (int k = 0; error.empty() && k < pg::kStreamCaseCount; ++k) {
            error = pg::stream_frame_packets(golden, k, *extractor, tables.get(), stream_check, stream);
        }
        if (!error.empty() || !write_file(out_dir + "/stream_linear.bin", stream)) {
            std::fprintf(stderr, "stream_linear.bin: %s\n", error.empty() ? "cannot write" : error.c_str());
            return 1;
        }
        manifest += "stream_linear.bin " + std::to_string(stream.size()) + "\n";
    }
    const auto telemetry = test::protocol_golden::telemetry_frame();
    if (telemetry.empty() || !write_file(out_dir + "/telemetry.bin", telemetry)) {
        std::fprintf(stderr, "cannot write the telemetry frame\n");
        return 1;
    }
    manifest += "telemetry.bin " + std::to_string(telemetry.size()) + "\n";
    std::vector<std::uint8_t> text(manifest.begin(), manifest.end());
    if (!write_file(out_dir + "/manifest.txt", text)) {
        std::fprintf(stderr, "cannot write the manifest\n");
        return 1;
    }
    return 0;
}
