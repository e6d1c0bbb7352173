#pragma once
// Why a C++ stream operation failed, for error messages: the system's reason (errno, which
// libstdc++'s file streams leave from the failed system call) or else the stream's state.
#include <ios>
#include <string>

namespace slv::io {

// `saved_errno`: errno read right after the failed operation (0 if none was set; clear errno first).
[[nodiscard]] std::string stream_failure_reason(const std::ios& stream, int saved_errno);

}  // namespace slv::io
