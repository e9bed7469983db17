// A small ordered JSON writer for summary files (summary.json, run manifests).
//
// Build a value tree and print it; object members keep the order in which they were set.
//
//   Json s = Json::object();
//   s.set("g_level", 40).set("kn0_N_m", 0.5e7).set("label", "40gRtest21");
//   s.set("settlement_mm", Json::array(settlements));     // a std::vector<double>
//   s["fit"].set("rmse_mm", 0.012);                        // nested object created on use
//   write_json("out/summary.json", s);
//
// Numbers: integers are printed exactly; doubles in the shortest form that reads back to the
// same double (std::to_chars), so from_chars(printed) == value.  NaN and +-inf have no JSON
// form and are written as null.  Strings are escaped (quote, backslash, control characters);
// invalid UTF-8 bytes are replaced by U+FFFD so the output is always valid JSON.
// There is deliberately no reader.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace scarp {

class Json {
 public:
  enum class Type { Null, Bool, Int, Double, String, Array, Object };

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), b_(b) {}
  template <class T>
  requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) Json(T v) {
    if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t)) {
      if (v > static_cast<T>(std::numeric_limits<std::int64_t>::max())) {
        type_ = Type::Double;
        d_ = static_cast<double>(v);
        return;
      }
    }
    type_ = Type::Int;
    i_ = static_cast<std::int64_t>(v);
  }
  Json(double d) : type_(Type::Double), d_(d) {}
  Json(float f) : type_(Type::Double), d_(static_cast<double>(f)) {}
  Json(std::string s) : type_(Type::String), s_(std::move(s)) {}
  Json(std::string_view s) : type_(Type::String), s_(s) {}
  Json(const char* s) : type_(Type::String), s_(s) {}

  static Json object();
  // An object from (key, value) pairs, in order: Json::object({{"a", 1}, {"b", "x"}}).
  static Json object(std::initializer_list<std::pair<std::string, Json>> members);
  static Json array();
  static Json array(std::initializer_list<Json> items);
  static Json array(std::span<const double> values);
  static Json array(std::span<const int> values);
  static Json array(std::span<const long> values);
  static Json array(const std::vector<std::string>& values);

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }

  // Object: sets a member (replacing an existing one in place, else appending).  A null value
  // becomes an object first.  Throws std::logic_error on other types.  Returns *this.
  Json& set(std::string_view key, Json value);
  // Object: the member named key, appended as null if missing (a null *this becomes an object).
  Json& operator[](std::string_view key);
  // Array: appends (a null *this becomes an array).  Returns *this.
  Json& push(Json value);
  std::size_t size() const;  // members or items; 0 for scalars

  // Prints the value.  indent > 0: pretty, members one per line and arrays of scalars on one
  // line; indent <= 0: compact, no whitespace.  Ends without a newline.
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;

  Type type_ = Type::Null;
  bool b_ = false;
  std::int64_t i_ = 0;
  double d_ = 0;
  std::string s_;
  std::vector<std::string> keys_;  // objects: keys_[k] names items_[k]
  std::vector<Json> items_;        // arrays and objects
};

// A double in shortest round-trip form; "null" for NaN and infinities.
std::string json_number(double v);
// s as a quoted, escaped JSON string.
std::string json_quote(std::string_view s);
// Writes value.dump(indent) plus a newline atomically (scarp::write_file_atomic).
void write_json(const std::string& path, const Json& value, int indent = 2);

}  // namespace scarp
