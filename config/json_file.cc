#include "config/json_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "config/json_path.h"
#include "config/scenario_error.h"

namespace otaform::config {
namespace {

using nlohmann::json;

std::string size_text(std::size_t bytes) {
  if (bytes % (1 << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes % (1 << 10) == 0) return std::to_string(bytes >> 10) + " KiB";  // a channel command
  return std::to_string(bytes) + " bytes";
}

/// Line and column (1-based) of byte `offset` of `text`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t k = 0; k < offset && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

/// At most ~120 characters of a message that may quote the input, as printable ASCII (control
/// characters and bytes that are not UTF-8 escaped the JSON way: the message is shown, logged and
/// sent back over DDS, where such bytes would break whatever prints it).
std::string shortened(std::string s) {
  constexpr std::size_t kMax = 120;
  const bool cut = s.size() > kMax;
  if (cut) s.resize(kMax);
  std::string text = json(s).dump(-1, ' ', true, json::error_handler_t::replace);
  text = text.substr(1, text.size() - 2);  // without the quotes of the JSON string
  return cut ? text + "..." : text;
}

/// What an integer literal beyond int64 was expected to be (no field takes one).
std::string integer_range(const std::string& literal) {
  return !literal.empty() && literal.front() == '-'
             ? "expected an integer of at least -2^63 = -9223372036854775808"
             : "expected an integer below 2^63 = 9223372036854775808";
}

/// nlohmann's SAX events built into a document, with the checks above and the field path of
/// every error.
class CheckedBuilder {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  CheckedBuilder(json& root, const std::string& text, std::string where)
      : root_(root), text_(text), where_(std::move(where)) {}

  bool null() { return add(nullptr); }
  bool boolean(bool v) { return add(v); }
  bool number_integer(number_integer_t v) { return add(v); }
  bool number_unsigned(number_unsigned_t v) {
    // No field takes an integer beyond int64 (seeds stop at 2^63): refused here, where the path is
    // known, instead of read as a negative number or reported as a confusing minimum.
    if (v > static_cast<number_unsigned_t>(std::numeric_limits<std::int64_t>::max())) {
      throw ScenarioError(location(), std::to_string(v), integer_range(std::to_string(v)));
    }
    return add(v);
  }
  bool number_float(number_float_t v, const string_t& text) {
    // nlohmann reads an integer literal too wide for 64 bits (18446744073709551616) as a double:
    // refused as the integer it was written as, not reported later as 1.8446744073709552e+19.
    if (text.find_first_of(".eE") == std::string::npos) {
      throw ScenarioError(location(), shortened(text), integer_range(text));
    }
    return add(v);
  }
  bool string(string_t& v) { return add(std::move(v)); }
  bool binary(binary_t& v) { return add(json::binary(std::move(v))); }

  bool start_object(std::size_t /*size*/) { return open(json::object(), false); }
  bool start_array(std::size_t /*size*/) { return open(json::array(), true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& k) {
    Frame& frame = frames_.back();
    if (!frame.keys.insert(k).second) {
      throw ScenarioError(location(), "",
                          "duplicate field '" + shortened(k) +
                              "' (a field may appear once in an object; the copies would "
                              "silently override each other)");
    }
    frame.key = k;
    slot_ = &(*frame.container)[k];
    return true;
  }

  bool parse_error(std::size_t byte, const std::string& last_token,
                   const nlohmann::detail::exception& e) {
    const auto [line, column] = line_column(text_, byte > 0 ? byte - 1 : 0);
    const std::string at = "line " + std::to_string(line) + ", column " + std::to_string(column) +
                           " (byte " + std::to_string(byte) + ")";
    if (e.id == 406) {  // out_of_range: number overflow parsing '1e999'
      // An integer literal of more than 308 digits: refused as the integer it was written as.
      if (last_token.find_first_of(".eE") == std::string::npos) {
        throw ScenarioError(location(), shortened(last_token),
                            integer_range(last_token) + " (at " + at + ")");
      }
      throw ScenarioError(location(), shortened(last_token),
                          "expected a number within +-1.7976931348623157e308 (at " + at + ")");
    }
    // "[json.exception.parse_error.101] parse error at line 3, column 5: <what>": keep <what>.
    std::string what = e.what();
    if (const auto p = what.find("column "); p != std::string::npos) {
      if (const auto colon = what.find(": ", p); colon != std::string::npos) {
        what = what.substr(colon + 2);
      }
    }
    throw ScenarioError(where_, "", "invalid JSON at " + at + ": " + shortened(what));
  }

 private:
  struct Frame {
    json* container = nullptr;
    bool array = false;
    std::size_t index = 0;  ///< arrays: the element being read
    std::string key;        ///< objects: the member being read
    std::unordered_set<std::string> keys;
  };

  /// "<where>: runs[1].timing.T", the member or element being read.
  std::string location() const {
    JsonPath path;
    for (const Frame& f : frames_) {
      if (f.array) {
        path = path[f.index];
      } else if (!f.keys.empty()) {  // a member has been named
        path = path / f.key;
      }
    }
    if (path.empty()) return where_;
    std::string text = path.str();
    if (text.size() > 80) text = text.substr(0, 60) + "...";  // deep documents: the beginning
    return where_ + ": " + text;
  }

  template <class Value>
  json* place(Value&& value) {
    if (frames_.empty()) {
      root_ = json(std::forward<Value>(value));
      return &root_;
    }
    Frame& frame = frames_.back();
    if (frame.array) {
      frame.container->push_back(json(std::forward<Value>(value)));
      return &frame.container->back();
    }
    *slot_ = json(std::forward<Value>(value));
    return slot_;
  }

  template <class Value>
  bool add(Value&& value) {
    place(std::forward<Value>(value));
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }

  bool open(json empty, bool array) {
    if (static_cast<int>(frames_.size()) >= kMaxJsonDepth) {
      throw ScenarioError(location(), "",
                          "nesting deeper than " + std::to_string(kMaxJsonDepth) +
                              " levels of arrays and objects (otaform reads no such document)");
    }
    json* container = place(std::move(empty));
    Frame frame;
    frame.container = container;
    frame.array = array;
    frames_.push_back(std::move(frame));
    return true;
  }

  bool close() {
    frames_.pop_back();
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }

  json& root_;
  const std::string& text_;
  std::string where_;
  std::vector<Frame> frames_;
  json* slot_ = nullptr;  ///< the object member the next value goes into
};

}  // namespace

std::string regular_file_error(const std::filesystem::path& file, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) {
    // ENAMETOOLONG, EACCES, ELOOP ... say what they are; a plain absence reads as one.
    return ec && ec != std::errc::no_such_file_or_directory
               ? "cannot open the file (" + ec.message() + ")"
               : "cannot open the file (it does not exist)";
  }
  if (!std::filesystem::is_regular_file(status)) {
    return "expected a regular file (not a directory, FIFO, socket or device)";
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_bytes) {
    return "expected a file of at most " + size_text(max_bytes) + ", it has " +
           std::to_string(size) + " bytes";
  }
  return "";
}

std::string read_regular_file(const std::filesystem::path& file, std::size_t max_bytes) {
  if (std::string why = regular_file_error(file, max_bytes); !why.empty()) {
    throw ScenarioError(file.string(), "", std::move(why));
  }
  const auto errno_text = [] { return std::error_code(errno, std::generic_category()).message(); };
  // O_NONBLOCK: a FIFO swapped in since the check above must not block the open either.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw ScenarioError(file.string(), "", "cannot open the file (" + errno_text() + ")");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    throw ScenarioError(file.string(), "",
                        "expected a regular file (not a directory, FIFO, socket or device)");
  }
  std::string text;
  if (static_cast<std::size_t>(st.st_size) <= max_bytes) {
    text.reserve(static_cast<std::size_t>(st.st_size));
  }
  std::vector<char> chunk(std::size_t{1} << 16);
  while (text.size() <= max_bytes) {  // bounded even if the file grows while it is read
    const ssize_t got = ::read(fd, chunk.data(), chunk.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0)
      throw ScenarioError(file.string(), "", "cannot read the file (" + errno_text() + ")");
    if (got == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(got));
  }
  if (text.size() > max_bytes) {
    throw ScenarioError(file.string(), "",
                        "expected a file of at most " + size_text(max_bytes) +
                            ", it grew beyond that while it was read");
  }
  return text;
}

nlohmann::json read_json_file(const std::filesystem::path& file, std::size_t max_bytes) {
  return parse_json_text(read_regular_file(file, max_bytes), file.string(), max_bytes);
}

nlohmann::json parse_json_text(const std::string& text, const std::string& where,
                               std::size_t max_bytes) {
  if (text.size() > max_bytes) {
    throw ScenarioError(where, "",
                        "expected at most " + size_text(max_bytes) + " of JSON, got more");
  }
  json root;
  CheckedBuilder builder(root, text, where);
  json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true);
  return root;
}

}  // namespace otaform::config
