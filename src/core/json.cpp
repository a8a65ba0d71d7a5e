// Strict JSON (json.h): nlohmann's SAX parser driving its own DOM builder, with the checks that
// the DOM parser does not make. nlohmann's parser is iterative, so depth costs no stack while
// parsing; what crashed before was dump() and the recursive walks of a 100,000-deep document,
// which the depth limit now keeps out.
#include "core/json.h"

#include "core/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <sys/stat.h>
#include <vector>

namespace meridian {

using nlohmann::json;

std::string quoteShort(std::string_view text, size_t max) {
    std::string out = "'";
    for (size_t i = 0; i < text.size() && i < max; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        // Control bytes would break the one-line message.
        if (c < 0x20 || c == 0x7f)
            out += fmt::format("\\x{:02x}", c);
        else
            out += char(c);
    }
    out += text.size() > max ? "'..." : "'";
    return out;
}

const char* jsonTypeName(const json& j) {
    switch (j.type()) {
    case json::value_t::null:
        return "null";
    case json::value_t::boolean:
        return "a boolean";
    case json::value_t::string:
        return "a string";
    case json::value_t::array:
        return "an array";
    case json::value_t::object:
        return "an object";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
        return "a number";
    default:
        return "something else";
    }
}

bool toFiniteFloat(double value, float& out) {
    if (!std::isfinite(value)) return false;
    // The conversion of a double beyond FLT_MAX is undefined behaviour, not inf: test first.
    if (std::fabs(value) > double(std::numeric_limits<float>::max())) return false;
    out = float(value);
    return std::isfinite(out);
}

namespace {

// The SAX events, forwarded to nlohmann's own DOM builder after the checks. One frame per open
// object or array gives the field path for messages and the keys seen so far in each object.
class StrictSax {
  public:
    StrictSax(json& root, const std::string& source, const JsonLimits& limits)
        : dom_(root, true), source_(source), limits_(limits) {}

    bool null() { return value() && dom_.null(); }
    bool boolean(bool v) { return value() && dom_.boolean(v); }
    bool number_integer(json::number_integer_t v) { return value() && dom_.number_integer(v); }
    bool number_unsigned(json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
    bool number_float(json::number_float_t v, const json::string_t& s) {
        return value() && dom_.number_float(v, s);
    }
    bool string(json::string_t& v) { return value() && dom_.string(v); }
    bool binary(json::binary_t& v) { return value() && dom_.binary(v); }

    bool start_object(std::size_t n) {
        open(true);
        return dom_.start_object(n);
    }
    bool key(json::string_t& k) {
        Frame& f = frames_.back();
        f.key = k;
        if (!f.keys.insert(k).second)
            fail("{}: {}: duplicate key (each field may be given once)", source_, path());
        return dom_.key(k);
    }
    bool end_object() {
        frames_.pop_back();
        return dom_.end_object();
    }
    bool start_array(std::size_t n) {
        open(false);
        return dom_.start_array(n);
    }
    bool end_array() {
        frames_.pop_back();
        return dom_.end_array();
    }

    template <class Exception>
    bool parse_error(std::size_t position, const std::string& lastToken, const Exception& e) {
        // The token that failed is the array's next element, whose value event never came.
        if (!frames_.empty() && !frames_.back().object) {
            frames_.back().index = frames_.back().next;
            frames_.back().next += 1;
        }
        const std::string where = path();
        if (e.id == 406) // out_of_range.406: a number literal that no double holds (1e999)
            fail("{}: {}number {} is out of range (not a finite double)", source_,
                 where.empty() ? "" : where + ": ", quoteShort(lastToken));
        // nlohmann's text is "[json.exception.parse_error.N] parse error at line L, column C:
        // syntax error while parsing ... - REASON; last read: 'TOKEN'": the token can be the
        // whole rest of the document (an unterminated string), so it is cut short here.
        std::string what = e.what();
        if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        if (auto p = what.find("; last read: "); p != std::string::npos) what.resize(p);
        if (what.size() > 200) what = what.substr(0, 200) + "...";
        fail("{}: invalid JSON: {} (byte {}, near {}{})", source_, what, position,
             quoteShort(lastToken), where.empty() ? "" : ", after field " + where);
    }

  private:
    struct Frame {
        bool object = false;
        std::set<std::string> keys; // objects: keys seen so far
        std::string key;            // objects: the current key
        size_t next = 0;            // arrays: index of the next element
        size_t index = 0;           // arrays: index of the current element
    };

    // Every value (scalar or container) in an array advances its index.
    bool value() {
        if (!frames_.empty() && !frames_.back().object) {
            frames_.back().index = frames_.back().next++;
        }
        return true;
    }
    void open(bool object) {
        value();
        if (frames_.size() >= limits_.maxDepth)
            fail("{}: {}: nested deeper than {} levels", source_,
                 path().empty() ? std::string("document") : path(), limits_.maxDepth);
        frames_.push_back({});
        frames_.back().object = object;
    }
    // The field being parsed: `fog.density`, `sky.up[2][1]`.
    std::string path() const {
        std::string p;
        for (const Frame& f : frames_) {
            if (f.object) {
                if (f.key.empty() && f.keys.empty()) break;
                if (!p.empty()) p += '.';
                p += quoteKey(f.key);
            } else {
                if (f.next == 0) break;
                p += fmt::format("[{}]", f.index);
            }
        }
        return p;
    }
    static std::string quoteKey(const std::string& k) {
        const bool plain =
            !k.empty() && k.size() <= 32 && std::all_of(k.begin(), k.end(), [](char c) {
                return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '+';
            });
        return plain ? k : quoteShort(k);
    }

    nlohmann::detail::json_sax_dom_parser<json> dom_;
    const std::string& source_;
    const JsonLimits& limits_;
    std::vector<Frame> frames_;
};

} // namespace

json parseJsonStrict(std::string_view text, const std::string& source, const JsonLimits& limits) {
    if (text.size() > limits.maxBytes)
        fail("{}: {} bytes is over the {} bytes a JSON file may have", source, text.size(),
             limits.maxBytes);
    json root;
    StrictSax sax(root, source, limits);
    if (!json::sax_parse(text, &sax, json::input_format_t::json, true))
        fail("{}: invalid JSON", source); // parse_error() throws first; kept for safety
    return root;
}

std::string readJsonText(const std::filesystem::path& path, const JsonLimits& limits) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        fail("{}: cannot open: {}", path.string(), std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail("{}: not a regular file", path.string());
    if (size_t(st.st_size) > limits.maxBytes)
        fail("{}: {} bytes is over the {} bytes a JSON file may have", path.string(),
             size_t(st.st_size), limits.maxBytes);
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail("{}: cannot open: {}", path.string(), std::strerror(errno));
    // One byte more than stat() said, to notice a file that grew since.
    const size_t expected = size_t(st.st_size);
    std::string text(expected + 1, '\0');
    const size_t got = std::fread(text.data(), 1, text.size(), f);
    const bool error = std::ferror(f) != 0;
    std::fclose(f);
    if (error) fail("{}: read error", path.string());
    if (got > expected) fail("{}: the file changed while it was read", path.string());
    text.resize(got);
    return text;
}

} // namespace meridian
