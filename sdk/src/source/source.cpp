#include "slv/source/source.hpp"

namespace slv::source {

const char* describe(EventKind kind) {
    switch (kind) {
        case EventKind::Connected: return "connected";
        case EventKind::Disconnected: return "disconnected: the source reconnects by itself";
        case EventKind::ConnectFailed: return "connect failed: the source tries again after a backoff";
        case EventKind::Damage: return "damaged bytes in the recording skipped";
        case EventKind::EndOfStream: return "end of the recording";
    }
    return "unknown event";
}

const char* describe(NextStatus status) {
    switch (status) {
        case NextStatus::Item: return "an item";
        case NextStatus::Timeout: return "no item within the timeout";
        case NextStatus::End: return "the end of the recording";
        case NextStatus::Busy: return "the source is started: its callbacks get the items, next() may not be called";
    }
    return "unknown next status";
}

Source::~Source() { stop(); }

NextResult Source::next(std::chrono::milliseconds timeout) {
    if (started_.load()) return {NextStatus::Busy, std::nullopt};
    return next_item(timeout);
}

bool Source::start(ItemCallback on_item) {
    std::lock_guard lock(control_);
    if (started_.load() || !on_item) return false;
    if (thread_.joinable()) thread_.join();  // a delivery that ended by itself
    stop_requested_ = false;
    started_ = true;
    thread_ = std::thread([this, on_item = std::move(on_item)] { deliver(on_item); });
    return true;
}

void Source::deliver(ItemCallback on_item) {
    // Short waits, so that stop() is noticed within 50 ms.
    constexpr std::chrono::milliseconds kPoll{50};
    delivery_id_ = std::this_thread::get_id();
    try {
        while (!stop_requested_.load()) {
            NextResult r = next_item(kPoll);
            if (r.status == NextStatus::Item) {
                on_item(*r.item);
            } else if (r.status == NextStatus::End) {
                Item end;
                end.value = Event{EventKind::EndOfStream, transport::LinkStatus::Ok, "end of the recording"};
                on_item(end);
                break;
            }
        }
    } catch (...) {
        // A callback that throws ends the delivery: an exception leaving this thread would end
        // the program.
    }
    delivery_id_ = std::thread::id{};
    started_ = false;
}

void Source::stop() {
    stop_requested_ = true;
    // From the callback: the thread ends when the callback returns; joining itself would hang.
    if (delivery_id_.load() == std::this_thread::get_id()) return;
    std::lock_guard lock(control_);
    if (thread_.joinable()) thread_.join();
}

void Source::wait() {
    if (delivery_id_.load() == std::this_thread::get_id()) return;
    std::lock_guard lock(control_);
    if (thread_.joinable()) thread_.join();
}

}  // namespace slv::source
