// A strict reader for the JSON files scarp writes itself (summary.json of every stage), for the
// sweep's aggregation (src/experiment/sweep.h).  RFC 8259: objects, arrays, strings (with
// escapes), numbers, true, false, null; anything else (trailing commas, comments, text after
// the value, nesting deeper than 200) is an InputError naming the file and the byte offset.
// Object members keep their order; a key given twice keeps the last value.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scarp {

class JsonValue {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  bool is_number() const { return type_ == Type::Number; }
  double number() const { return number_; }
  bool boolean() const { return bool_; }
  const std::string& string() const { return string_; }
  const std::vector<JsonValue>& items() const { return items_; }
  const std::vector<std::pair<std::string, JsonValue>>& members() const { return members_; }

  // The member `key` of an object; nullptr when this is not an object or has no such member.
  const JsonValue* get(std::string_view key) const;
  // A member by a dotted path through nested objects ("distortion_zone.mean_band_width_mm").
  const JsonValue* find(std::string_view dotted_path) const;

 private:
  friend class JsonParser;
  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<JsonValue> items_;
  std::vector<std::pair<std::string, JsonValue>> members_;
};

// `name` is used in messages.  Throws InputError.
JsonValue parse_json(std::string_view text, const std::string& name);
JsonValue read_json(const std::string& path);

}  // namespace scarp
