#pragma once
/// A field path in a JSON document, spelled the way users read it:
/// "runs[1].agents[3].dynamics.kappa".

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace otaform::config {

class JsonPath {
 public:
  /// The document root (an empty path).
  JsonPath() = default;
  /// A path that starts at a named root, e.g. JsonPath("base") or JsonPath("runs[1]").
  explicit JsonPath(std::string root) : text_(std::move(root)) {}

  /// The member `key` of this object: "a.b" / "c" -> "a.b.c".
  JsonPath operator/(std::string_view key) const;
  /// The element `index` of this array: "a.b" [2] -> "a.b[2]".
  JsonPath operator[](std::size_t index) const;

  bool empty() const { return text_.empty(); }
  /// The path text; empty for the root.
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

}  // namespace otaform::config
