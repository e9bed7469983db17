#include "output/json.h"

#include "io/number.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"

namespace scarp {

Json Json::object() {
  Json j;
  j.type_ = Type::Object;
  return j;
}

Json Json::object(std::initializer_list<std::pair<std::string, Json>> members) {
  Json j = object();
  for (const auto& [k, v] : members) j.set(k, v);
  return j;
}

Json Json::array() {
  Json j;
  j.type_ = Type::Array;
  return j;
}

Json Json::array(std::initializer_list<Json> items) {
  Json j = array();
  j.items_.assign(items.begin(), items.end());
  return j;
}

Json Json::array(std::span<const double> values) {
  Json j = array();
  j.items_.reserve(values.size());
  for (double v : values) j.items_.emplace_back(v);
  return j;
}

Json Json::array(std::span<const int> values) {
  Json j = array();
  j.items_.reserve(values.size());
  for (int v : values) j.items_.emplace_back(v);
  return j;
}

Json Json::array(std::span<const long> values) {
  Json j = array();
  j.items_.reserve(values.size());
  for (long v : values) j.items_.emplace_back(v);
  return j;
}

Json Json::array(const std::vector<std::string>& values) {
  Json j = array();
  j.items_.reserve(values.size());
  for (const auto& v : values) j.items_.emplace_back(v);
  return j;
}

Json& Json::set(std::string_view key, Json value) {
  (*this)[key] = std::move(value);
  return *this;
}

Json& Json::operator[](std::string_view key) {
  if (type_ == Type::Null) type_ = Type::Object;
  if (type_ != Type::Object)
    throw std::logic_error("Json: member '" + std::string(key) +
                           "' set on a value that is not an object");
  for (std::size_t k = 0; k < keys_.size(); ++k)
    if (keys_[k] == key) return items_[k];
  keys_.emplace_back(key);
  items_.emplace_back();
  return items_.back();
}

Json& Json::push(Json value) {
  if (type_ == Type::Null) type_ = Type::Array;
  if (type_ != Type::Array) throw std::logic_error("Json: push on a value that is not an array");
  items_.push_back(std::move(value));
  return *this;
}

std::size_t Json::size() const {
  return (type_ == Type::Array || type_ == Type::Object) ? items_.size() : 0;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  return shortest(v);
}

namespace {

// Length of the valid UTF-8 sequence starting at s[i], or 0 if the bytes there are invalid
// (overlong forms, surrogates and code points above U+10FFFF are invalid).
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned c = b(i);
  std::size_t n;
  unsigned cp;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1Fu;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0Fu;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07u;
  } else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
  if (cp >= 0xD800 && cp <= 0xDFFF) return 0;
  return n;
}

void quote_to(std::string& out, std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  out += '"';
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_sequence(s, i);
      if (n == 0) {
        out += "\\ufffd";
        ++i;
      } else {
        out.append(s.substr(i, n));
        i += n;
      }
      continue;
    }
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 0xF];
        } else {
          out += static_cast<char>(c);
        }
    }
    ++i;
  }
  out += '"';
}

bool is_container(Json::Type t) { return t == Json::Type::Array || t == Json::Type::Object; }

}  // namespace

std::string json_quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  quote_to(out, s);
  return out;
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  const bool pretty = indent > 0;
  const auto newline = [&](int d) {
    out += '\n';
    out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(d), ' ');
  };
  switch (type_) {
    case Type::Null:
      out += "null";
      return;
    case Type::Bool:
      out += b_ ? "true" : "false";
      return;
    case Type::Int:
      out += std::to_string(i_);
      return;
    case Type::Double:
      out += json_number(d_);
      return;
    case Type::String:
      quote_to(out, s_);
      return;
    case Type::Array: {
      if (items_.empty()) {
        out += "[]";
        return;
      }
      bool flat = true;
      for (const auto& it : items_) flat = flat && !is_container(it.type_);
      out += '[';
      for (std::size_t k = 0; k < items_.size(); ++k) {
        if (k) out += pretty && flat ? ", " : ",";
        if (pretty && !flat) newline(depth + 1);
        items_[k].dump_to(out, indent, depth + 1);
      }
      if (pretty && !flat) newline(depth);
      out += ']';
      return;
    }
    case Type::Object: {
      if (items_.empty()) {
        out += "{}";
        return;
      }
      out += '{';
      for (std::size_t k = 0; k < items_.size(); ++k) {
        if (k) out += ',';
        if (pretty) newline(depth + 1);
        quote_to(out, keys_[k]);
        out += pretty ? ": " : ":";
        items_[k].dump_to(out, indent, depth + 1);
      }
      if (pretty) newline(depth);
      out += '}';
      return;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

void write_json(const std::string& path, const Json& value, int indent) {
  write_file_atomic(path, value.dump(indent) + "\n");
}

}  // namespace scarp
