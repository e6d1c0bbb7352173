#include "slv/io/json_input.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

namespace slv::io {

namespace {

// Thrown from the parser callback: nlohmann has no other way to stop a parse early.
struct TooDeep {};

// Where the parser is, as a field path ("lasers[1].origin_mm[2]"), kept from the callback's
// events so that an error can name the field it happened in.
class PathTracker {
public:
    void open(bool array) { frames_.push_back({array, 0, {}}); }
    void close() {
        if (!frames_.empty()) frames_.pop_back();
        element_done();
    }
    void key(const std::string& name) {
        if (!frames_.empty()) frames_.back().key = name;
    }
    void element_done() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    }
    [[nodiscard]] std::string path() const {
        std::string out;
        for (const Frame& f : frames_) {
            if (f.array) {
                out.append("[").append(std::to_string(f.index)).append("]");
            } else if (!f.key.empty()) {
                if (!out.empty()) out.append(".");
                out.append(f.key);
            }
        }
        return out;
    }

private:
    struct Frame {
        bool array = false;
        std::size_t index = 0;
        std::string key;
    };
    std::vector<Frame> frames_;
};

template <class Json>
Json parse_bounded(std::string_view text, const std::string& what, int max_depth) {
    using Event = typename Json::parse_event_t;
    PathTracker where;
    const typename Json::parser_callback_t bound = [max_depth, &where](int depth, Event event, Json& parsed) {
        switch (event) {
            case Event::object_start:
            case Event::array_start:
                // `depth` counts the containers already open; the one starting now would be one more.
                if (depth >= max_depth) throw TooDeep{};
                where.open(event == Event::array_start);
                break;
            case Event::object_end:
            case Event::array_end: where.close(); break;
            case Event::key: where.key(parsed.template get<std::string>()); break;
            case Event::value: where.element_done(); break;
        }
        return true;
    };
    const auto at = [&where] {
        const std::string path = where.path();
        std::string note;
        if (!path.empty()) note.append(" (at field '").append(path).append("')");
        return note;
    };
    try {
        return Json::parse(text.begin(), text.end(), bound);
    } catch (const TooDeep&) {
        throw JsonInputError(what + ": JSON nested deeper than " + std::to_string(max_depth) + " levels" + at() +
                             " is refused (no document of this format nests so deep; the file is damaged or not one "
                             "of ours)");
    } catch (const typename Json::out_of_range& e) {
        throw JsonInputError(what + ": a number" + at() + " is beyond the range of a double: " + e.what() + "; write a finite number");
    } catch (const typename Json::exception& e) {
        throw JsonInputError(what + ": not valid JSON" + at() + ": " + e.what());
    }
}

}  // namespace

nlohmann::json parse_json(std::string_view text, const std::string& what, int max_depth) {
    return parse_bounded<nlohmann::json>(text, what, max_depth);
}

nlohmann::ordered_json parse_ordered_json(std::string_view text, const std::string& what, int max_depth) {
    return parse_bounded<nlohmann::ordered_json>(text, what, max_depth);
}

nlohmann::json read_json_file(const std::filesystem::path& path, int max_depth) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw JsonInputError(path.string() + ": cannot open: " + ec.message());
    if (size > kMaxJsonFileBytes) {
        throw JsonInputError(path.string() + ": " + std::to_string(size) + " bytes is larger than the " +
                             std::to_string(kMaxJsonFileBytes) + " bytes a JSON file of this project may have");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int error = errno;
        throw JsonInputError(path.string() + ": cannot open: " + std::strerror(error));
    }
    std::string text(static_cast<std::size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (static_cast<std::uintmax_t>(in.gcount()) != size) {
        throw JsonInputError(path.string() + ": reading failed (the file changed while being read?)");
    }
    return parse_json(text, path.string(), max_depth);
}

}  // namespace slv::io
