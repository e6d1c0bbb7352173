#include "slv/io/stream_error.hpp"

#include <cerrno>
#include <cstring>

namespace slv::io {

std::string stream_failure_reason(const std::ios& stream, int saved_errno) {
    std::string reason(saved_errno != 0 ? std::strerror(saved_errno) : "no system error given");
    if (stream.bad()) {
        reason.append(" (stream state: bad)");
    } else if (stream.fail()) {
        reason.append(" (stream state: fail)");
    }
    if (saved_errno == ENOSPC || saved_errno == EDQUOT) reason += "; free disk space or write to another disk";
    if (saved_errno == EACCES || saved_errno == EROFS || saved_errno == EPERM) reason += "; choose a directory you may write to";
    if (saved_errno == ENOENT || saved_errno == ENOTDIR) reason += "; check that the directory exists";
    if (saved_errno == EFBIG) reason += "; the file outgrew the size limit (ulimit -f) of the process or file system";
    return reason;
}

}  // namespace slv::io
