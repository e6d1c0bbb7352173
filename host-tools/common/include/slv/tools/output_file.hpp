#pragma once
// Writing a tool's output files with every step checked: open, write, flush and close. A failure
// throws std::runtime_error with the file's name and the system's reason ("No space left on
// device"), so that a full disk or a missing directory never passes as a written report.
#include <filesystem>
#include <string_view>

namespace slv::tools {

// Creates (truncates) `path` and writes `text` to it. Throws on any failure.
void write_text_file(const std::filesystem::path& path, std::string_view text);

}  // namespace slv::tools
