#include "io/record.h"

#include "io/number.h"

#include <charconv>
#include <cmath>
#include <filesystem>

namespace scarp::record {

namespace detail {

namespace {
void skip_blanks(std::string_view t, std::size_t& pos) {
  while (pos < t.size() && (t[pos] == ' ' || t[pos] == '\t')) ++pos;
}
template <class T>
bool get_number(std::string_view t, std::size_t& pos, T& v) {
  skip_blanks(t, pos);
  const char* b = t.data() + pos;
  const char* e = t.data() + t.size();
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p == b) return false;
  if (p != e && *p != ' ' && *p != '\t') return false;  // a token ends at a blank
  pos = static_cast<std::size_t>(p - t.data());
  return true;
}
}  // namespace

void put_scalar(std::string& s, double v) { append_shortest(s, v); }
void put_scalar(std::string& s, bool v) { s += v ? "true" : "false"; }
void put_scalar(std::string& s, long long v) { append_shortest(s, v); }
void put_scalar(std::string& s, unsigned long long v) { append_shortest(s, v); }
void put_scalar(std::string& s, const std::string& v) {
  s += '"';
  for (char c : v) {
    if (c == '\\' || c == '"') {
      s += '\\';
      s += c;
    } else if (c == '\n') {
      s += "\\n";
    } else if (c == '\r') {
      s += "\\r";
    } else {
      s += c;
    }
  }
  s += '"';
}

bool get_scalar(std::string_view t, std::size_t& pos, double& v) {
  skip_blanks(t, pos);
  // std::from_chars takes no leading '+'; "-nan" and "-inf" it reads
  return get_number(t, pos, v);
}
bool get_scalar(std::string_view t, std::size_t& pos, long long& v) { return get_number(t, pos, v); }
bool get_scalar(std::string_view t, std::size_t& pos, unsigned long long& v) {
  skip_blanks(t, pos);
  if (pos < t.size() && t[pos] == '-') return false;  // from_chars would wrap it
  return get_number(t, pos, v);
}
bool get_scalar(std::string_view t, std::size_t& pos, bool& v) {
  skip_blanks(t, pos);
  for (const auto& [word, value] : {std::pair{std::string_view("true"), true},
                                    std::pair{std::string_view("false"), false}}) {
    if (t.substr(pos, word.size()) == word &&
        (pos + word.size() == t.size() || t[pos + word.size()] == ' ')) {
      v = value;
      pos += word.size();
      return true;
    }
  }
  return false;
}
bool get_scalar(std::string_view t, std::size_t& pos, std::string& v) {
  skip_blanks(t, pos);
  if (pos >= t.size() || t[pos] != '"') return false;
  v.clear();
  for (std::size_t k = pos + 1; k < t.size(); ++k) {
    const char c = t[k];
    if (c == '"') {
      pos = k + 1;
      return true;
    }
    if (c != '\\') {
      v += c;
      continue;
    }
    if (++k >= t.size()) return false;
    switch (t[k]) {
      case '\\': v += '\\'; break;
      case '"': v += '"'; break;
      case 'n': v += '\n'; break;
      case 'r': v += '\r'; break;
      default: return false;
    }
  }
  return false;  // no closing quote
}
bool at_end(std::string_view t, std::size_t pos) {
  skip_blanks(t, pos);
  return pos == t.size();
}

}  // namespace detail

std::optional<std::string> TextReader::next_line() {
  if (!std::getline(in_, line_)) return std::nullopt;
  ++line_no_;
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  return line_;
}

void TextReader::fail(const std::string& what) const {
  throw RecordError(where_ + ": line " + std::to_string(line_no_) + ": " + what);
}

void TextReader::expect_line(std::string_view text) {
  const std::optional<std::string> l = next_line();
  if (!l) fail("ended early (expected '" + std::string(text) + "')");
  if (*l != text) fail("expected '" + std::string(text) + "', found '" + l->substr(0, 80) + "'");
}

std::string_view TextReader::expect_key(const char* name) {
  if (!next_line()) fail(std::string("ended early (expected '") + name + "')");
  const std::string_view l = line_;
  const std::size_t n = std::char_traits<char>::length(name);
  if (l.size() < n + 3 || l.substr(0, n) != name || l.substr(n, 3) != " = ")
    fail(std::string("expected '") + name + " = ...', found '" + line_.substr(0, 80) + "'");
  return l.substr(n + 3);
}

std::optional<std::string> read_text_if_exists(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  return read_file(path);
}

}  // namespace scarp::record
