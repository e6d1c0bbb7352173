#pragma once
// open(uri): the one entry point to every kind of source (source_uri.hpp for the addresses).
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "slv/source/live_source.hpp"
#include "slv/source/recording_source.hpp"
#include "slv/source/source.hpp"
#include "slv/source/source_uri.hpp"

namespace slv::source {

enum class OpenProblem {
    BadUri,             // the address does not parse (the message names the part)
    LinkFailed,         // the first connection failed (link_status() says how: not found, busy, permission, ...)
    RecordingUnusable,  // the recording cannot be read (missing, not a recording, newer format)
};
[[nodiscard]] const char* describe(OpenProblem problem);

class OpenError : public std::runtime_error {
public:
    OpenError(OpenProblem problem, const std::string& message, transport::LinkStatus link_status = transport::LinkStatus::Ok)
        : std::runtime_error(message), problem_(problem), link_status_(link_status) {}
    [[nodiscard]] OpenProblem problem() const { return problem_; }
    [[nodiscard]] transport::LinkStatus link_status() const { return link_status_; }

private:
    OpenProblem problem_;
    transport::LinkStatus link_status_;
};

struct OpenOptions {
    LiveOptions live;
    ReplayOptions replay;
};

// Opens the source `uri` names. A live source is connected once here (so that a busy port or a
// refused connection is an OpenError at once); after that it reconnects by itself. Throws
// OpenError.
[[nodiscard]] std::unique_ptr<Source> open(std::string_view uri, const OpenOptions& options = {});

}  // namespace slv::source
