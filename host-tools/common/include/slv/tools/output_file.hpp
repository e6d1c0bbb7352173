#pragma once
// Writing a tool's output files with every step checked: open, write, flush and close. A failure
// throws std::runtime_error with the file's name and the system's reason ("No space left on
// device"), so that a full disk or a missing directory never passes as a written report.
#include <filesystem>
#include <string_view>

namespace slv::tools {

// Creates (truncates) `path` and writes `text` to it. Throws on any failure.
void write_text_file(const std::filesystem::path& path, std::string_view text);

// A tool's last step: flushes the standard output and checks it was written (a full disk or a
// closed pipe fails only there). Returns `status`, or 1 after a line on stderr naming the tool and
// the reason if the output was lost and `status` was 0.
[[nodiscard]] int finish_output(int status, const char* tool);

}  // namespace slv::tools
