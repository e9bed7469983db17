// Records described once by a field table, and the text form and done-manifest made from it.
//
// A record type T gets its table by specialising scarp::record::Fields:
//
//   template <> struct record::Fields<LevelResult> {
//     static constexpr const char* name = "consolidate-level";
//     template <class S, class F> static void each(S& r, F&& f) {   // S: T or const T
//       f("g_level", r.g_level);
//       f("steps", r.steps);
//     }
//   };
//
// One table both writes and reads, so a field added to it is written and read back in the
// same place; the text form names every field, so reading an older or damaged record fails
// with the line and the field expected, never by shifting values into the wrong members.
//
// Field types: bool, the integer types, double, std::string, a described record, and
// std::vector of any of these (vectors of vectors too).
//
// Text form, one value per line, in table order:
//   name = 12                    a number (doubles in the shortest text that reads back to the
//                                same bits: std::to_chars; "nan", "inf", "-inf")
//   name = "a \"b\"\n"           a string, quoted, with \\ \" \n escaped
//   name = 3 1.5 2 nan           a vector of numbers: its size, then the values
//   name = {  ...  }             a described record: its lines, then a line "}"
//   name = 2   - = ...  - = ...  a vector of anything else: its size, then each element as a
//                                value named "-"
// A whole record (to_text) is framed by a line "<Fields<T>::name> <version>" and a line "end",
// so a payload can continue after it (a checkpoint's World state).
#pragma once

#include <concepts>
#include <cstdint>
#include <istream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/errors.h"
#include "io/atomic_file.h"

namespace scarp::record {

template <class T>
struct Fields;  // specialised per record type

template <class T>
concept Described = requires {
  { Fields<std::remove_const_t<T>>::name } -> std::convertible_to<const char*>;
};

template <class T>
struct is_vector : std::false_type {};
template <class E, class A>
struct is_vector<std::vector<E, A>> : std::true_type {};

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::same_as<T, std::string>;

// A record that cannot be read: one line naming where and what.
struct RecordError : InputError {
  using InputError::InputError;
};

namespace detail {
void put_scalar(std::string& s, double v);
void put_scalar(std::string& s, bool v);
void put_scalar(std::string& s, long long v);
void put_scalar(std::string& s, unsigned long long v);
void put_scalar(std::string& s, const std::string& v);
template <class T>
  requires std::is_integral_v<T>
void put_scalar(std::string& s, T v) {
  if constexpr (std::is_signed_v<T>)
    put_scalar(s, static_cast<long long>(v));
  else
    put_scalar(s, static_cast<unsigned long long>(v));
}
// Each parser consumes one token of `text` from `pos` (a quoted string for strings) and
// returns false when there is none or it is malformed or out of range.
bool get_scalar(std::string_view text, std::size_t& pos, double& v);
bool get_scalar(std::string_view text, std::size_t& pos, bool& v);
bool get_scalar(std::string_view text, std::size_t& pos, long long& v);
bool get_scalar(std::string_view text, std::size_t& pos, unsigned long long& v);
bool get_scalar(std::string_view text, std::size_t& pos, std::string& v);
template <class T>
  requires std::is_integral_v<T>
bool get_scalar(std::string_view text, std::size_t& pos, T& v) {
  using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
  Wide w{};
  if (!get_scalar(text, pos, w)) return false;
  if (w < static_cast<Wide>(std::numeric_limits<T>::min()) ||
      w > static_cast<Wide>(std::numeric_limits<T>::max()))
    return false;
  v = static_cast<T>(w);
  return true;
}
bool at_end(std::string_view text, std::size_t pos);  // only blanks left
}  // namespace detail

// Writes fields as text (the `f` of a Fields table).
class TextWriter {
 public:
  template <class T>
  void operator()(const char* name, const T& v) {
    text += name;
    text += " = ";
    value(v);
  }
  std::string text;

 private:
  template <class T>
  void value(const T& v) {
    if constexpr (Described<T>) {
      text += "{\n";
      Fields<T>::each(v, *this);
      text += "}\n";
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      detail::put_scalar(text, static_cast<unsigned long long>(v.size()));
      if constexpr (std::is_arithmetic_v<E>) {
        for (const E& x : v) {
          text += ' ';
          detail::put_scalar(text, x);
        }
        text += '\n';
      } else {
        text += '\n';
        for (const E& x : v) (*this)("-", x);
      }
    } else {
      static_assert(Scalar<T>, "record field of a type the codec does not know");
      detail::put_scalar(text, v);
      text += '\n';
    }
  }
};

// Reads fields back (the `f` of a Fields table), strictly in table order.
class TextReader {
 public:
  // `where` names the source in messages (a path); lines are counted from `first_line`.
  TextReader(std::istream& in, std::string where, long first_line = 1)
      : in_(in), where_(std::move(where)), line_no_(first_line - 1) {}

  template <class T>
  void operator()(const char* name, T& v) {
    const std::string_view rest = expect_key(name);
    value(name, rest, v);
  }
  // The next line, exactly `text`; else a RecordError.
  void expect_line(std::string_view text);
  // The next line (nullopt at the end of the input).
  std::optional<std::string> next_line();
  [[noreturn]] void fail(const std::string& what) const;
  long line_number() const { return line_no_; }

 private:
  std::string_view expect_key(const char* name);
  template <class T>
  void value(const char* name, std::string_view rest, T& v) {
    std::size_t pos = 0;
    if constexpr (Described<T>) {
      if (rest != "{") fail(std::string("expected '{' after '") + name + " ='");
      Fields<T>::each(v, *this);
      expect_line("}");
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      unsigned long long n = 0;
      if (!detail::get_scalar(rest, pos, n) || n > kMaxElements)
        fail(std::string("malformed size of '") + name + "'");
      v.clear();
      v.resize(static_cast<std::size_t>(n));
      if constexpr (std::is_arithmetic_v<E>) {
        for (E& x : v)
          if (!detail::get_scalar(rest, pos, x)) fail(std::string("malformed values of '") + name + "'");
        if (!detail::at_end(rest, pos)) fail(std::string("more values than the size of '") + name + "'");
      } else {
        if (!detail::at_end(rest, pos)) fail(std::string("malformed size of '") + name + "'");
        for (E& x : v) (*this)("-", x);
      }
    } else {
      static_assert(Scalar<T>, "record field of a type the codec does not know");
      if (!detail::get_scalar(rest, pos, v) || !detail::at_end(rest, pos))
        fail(std::string("malformed value of '") + name + "'");
    }
  }
  static constexpr unsigned long long kMaxElements = 1ULL << 32;
  std::istream& in_;
  std::string where_;
  long line_no_;
  std::string line_;
};

template <class T>
  requires Described<T>
constexpr int version() {
  if constexpr (requires { Fields<T>::version; })
    return Fields<T>::version;
  else
    return 1;
}

// The record framed: "<name> <version>", its fields, "end".
template <Described T>
std::string to_text(const T& r) {
  TextWriter w;
  w.text = std::string(Fields<T>::name) + " " + std::to_string(version<T>()) + "\n";
  Fields<T>::each(r, w);
  w.text += "end\n";
  return w.text;
}

// Reads a framed record (its input may go on after it).  RecordError, one line naming the
// source and the line, when it is another record, another version, or malformed.
template <Described T>
T read_record(TextReader& rd) {
  T r{};
  rd.expect_line(std::string(Fields<T>::name) + " " + std::to_string(version<T>()));
  Fields<T>::each(r, rd);
  rd.expect_line("end");
  return r;
}
template <Described T>
T from_text(std::istream& in, const std::string& where) {
  TextReader rd(in, where);
  return read_record<T>(rd);
}
template <Described T>
T from_text(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  return from_text<T>(in, where);
}

// ----- done-manifests -----
//
// A stage that finishes writes <stage folder>/<layout::kDone>: which stage, the fingerprint of
// the configuration that made it, and its result record; written atomically and last, so its
// presence means every other file of the stage is written.

struct DoneHeader {
  std::string stage;        // "generate", "consolidate", "calibrate", "fault"
  std::string fingerprint;  // stage_fingerprint (or the experiment's) of what made it
};
template <>
struct Fields<DoneHeader> {
  static constexpr const char* name = "scarp-done";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("stage", r.stage);
    f("fingerprint", r.fingerprint);
  }
};

template <Described T>
struct Done {
  DoneHeader header;
  T result;
};

// The file's text; nullopt when it does not exist; InputError when it cannot be read.
std::optional<std::string> read_text_if_exists(const std::string& path);

template <Described T>
void write_done(const std::string& path, const DoneHeader& h, const T& result) {
  write_file_atomic(path, to_text(h) + to_text(result));
}

// The manifest at `path`: nullopt when there is none; RecordError when it is unreadable, of
// another stage or of another record version (a finished stage of an older scarp).
template <Described T>
std::optional<Done<T>> read_done(const std::string& path, std::string_view stage) {
  const std::optional<std::string> text = read_text_if_exists(path);
  if (!text) return std::nullopt;
  std::istringstream in(*text);
  TextReader rd(in, path);
  Done<T> d;
  d.header = read_record<DoneHeader>(rd);
  if (d.header.stage != stage)
    throw RecordError(path + ": the done-manifest of a " + d.header.stage + " stage, not " +
                      std::string(stage));
  d.result = read_record<T>(rd);
  return d;
}

}  // namespace scarp::record
