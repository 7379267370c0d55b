#include "config/json_path.h"

namespace otaform::config {

JsonPath JsonPath::operator/(std::string_view key) const {
  return JsonPath(text_.empty() ? std::string(key) : text_ + "." + std::string(key));
}

JsonPath JsonPath::operator[](std::size_t index) const {
  return JsonPath(text_ + "[" + std::to_string(index) + "]");
}

}  // namespace otaform::config
