// A main for the fuzz targets in builds without libFuzzer (GCC, the host-release and host-asan
// presets): runs LLVMFuzzerTestOneInput on every file of the folders (or files) it is given, so
// the seed corpora and every input a fuzzer once broke on are replayed by ctest on each build.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int replay(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        std::fprintf(stderr, "replay: cannot open %s\n", file.c_str());
        return 1;
    }
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    (void)LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    int inputs = 0;
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path path = argv[i];
        std::error_code error;
        if (std::filesystem::is_directory(path, error)) {
            for (const auto& entry : std::filesystem::recursive_directory_iterator(path)) {
                if (entry.is_regular_file()) {
                    if (replay(entry.path()) != 0) {
                        return 1;
                    }
                    ++inputs;
                }
            }
        } else if (replay(path) == 0) {
            ++inputs;
        } else {
            return 1;
        }
    }
    if (inputs == 0) {
        std::fprintf(stderr, "replay: no input found (give corpus folders or files)\n");
        return 1;
    }
    std::printf("replay: %d inputs, no crash\n", inputs);
    return 0;
}
