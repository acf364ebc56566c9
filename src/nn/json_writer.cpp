#include "nn/json_writer.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace needlesteer::nn {

// ---- writer ----------------------------------------------------------------------------------

void JsonWriter::before_value() {
  if (open_.empty()) {
    NS_CHECK(out_.empty(), "JsonWriter: a second top-level value");
    return;
  }
  if (open_.back() == '{') {
    NS_CHECK(after_key_, "JsonWriter: a value in an object without a key");
    after_key_ = false;
    return;
  }
  if (!empty_.back()) out_ += ',';
  empty_.back() = false;
}

JsonWriter& JsonWriter::begin_object() {
  before_value();
  out_ += '{';
  open_.push_back('{');
  empty_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  NS_CHECK(!open_.empty() && open_.back() == '{' && !after_key_, "JsonWriter: unbalanced end_object");
  out_ += '}';
  open_.pop_back();
  empty_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  before_value();
  out_ += '[';
  open_.push_back('[');
  empty_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  NS_CHECK(!open_.empty() && open_.back() == '[', "JsonWriter: unbalanced end_array");
  out_ += ']';
  open_.pop_back();
  empty_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  NS_CHECK(!open_.empty() && open_.back() == '{' && !after_key_, "JsonWriter: a key outside an object");
  if (!empty_.back()) out_ += ',';
  empty_.back() = false;
  out_ += json_quote(name);
  out_ += ':';
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view s) {
  before_value();
  out_ += json_quote(s);
  return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t v) {
  before_value();
  out_ += std::to_string(v);
  return *this;
}

JsonWriter& JsonWriter::number(double v) {
  NS_CHECK(std::isfinite(v), "JsonWriter: JSON has no inf or nan");
  before_value();
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out_.append(buf, r.ptr);
  return *this;
}

JsonWriter& JsonWriter::boolean(bool v) {
  before_value();
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::raw(std::string_view json) {
  before_value();
  out_ += json;
  return *this;
}

const std::string& JsonWriter::str() const {
  NS_CHECK(open_.empty() && !out_.empty(), "JsonWriter: the document is not complete");
  return out_;
}

// ---- checker ---------------------------------------------------------------------------------

namespace {

constexpr int kMaxDepth = 256;  // deeper documents are refused rather than overflowing the stack

class Checker {
 public:
  explicit Checker(std::string_view t) : t_(t) {}

  std::vector<std::pair<std::string_view, std::string_view>> top_object() {
    std::vector<std::pair<std::string_view, std::string_view>> members;
    skip_ws();
    if (peek() != '{') fail("expected a JSON object");
    ++i_;
    skip_ws();
    if (peek() == '}') {
      ++i_;
    } else {
      for (;;) {
        skip_ws();
        const std::string_view name = string_literal();
        skip_ws();
        expect(':');
        skip_ws();
        const std::size_t start = i_;
        value(1);
        members.emplace_back(name.substr(1, name.size() - 2), t_.substr(start, i_ - start));
        skip_ws();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}');
        break;
      }
    }
    skip_ws();
    if (i_ != t_.size()) fail("unexpected text after the object");
    return members;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw JsonSyntaxError(i_, what); }
  int peek() const { return i_ < t_.size() ? static_cast<unsigned char>(t_[i_]) : -1; }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  void skip_ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r')) ++i_;
  }
  static bool is_digit(int c) { return c >= '0' && c <= '9'; }
  static bool is_hex(int c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

  void value(int depth) {
    if (depth > kMaxDepth) fail("nested deeper than " + std::to_string(kMaxDepth));
    switch (peek()) {
      case '{': container(depth, '}'); return;
      case '[': container(depth, ']'); return;
      case '"': string_literal(); return;
      case 't': word("true"); return;
      case 'f': word("false"); return;
      case 'n': word("null"); return;
      default: number();
    }
  }

  void container(int depth, char close) {
    ++i_;
    skip_ws();
    if (peek() == close) {
      ++i_;
      return;
    }
    for (;;) {
      skip_ws();
      if (close == '}') {
        string_literal();
        skip_ws();
        expect(':');
        skip_ws();
      }
      value(depth + 1);
      skip_ws();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      expect(close);
      return;
    }
  }

  // Returns the literal with its quotes.
  std::string_view string_literal() {
    const std::size_t start = i_;
    expect('"');
    for (;;) {
      const int c = peek();
      if (c < 0) fail("unterminated string");
      if (c < 0x20) fail("control character in a string");
      ++i_;
      if (c == '"') break;
      if (c != '\\') continue;
      const int e = peek();
      if (e == 'u') {
        ++i_;
        for (int k = 0; k < 4; ++k, ++i_)
          if (!is_hex(peek())) fail("bad \\u escape");
      } else if (e == '"' || e == '\\' || e == '/' || e == 'b' || e == 'f' || e == 'n' || e == 'r' || e == 't') {
        ++i_;
      } else {
        fail("bad escape");
      }
    }
    return t_.substr(start, i_ - start);
  }

  void word(std::string_view w) {
    if (t_.substr(i_, w.size()) != w) fail("unexpected character");
    i_ += w.size();
  }

  void number() {  // -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    if (peek() == '-') ++i_;
    if (peek() == '0') {
      ++i_;
    } else if (is_digit(peek())) {
      while (is_digit(peek())) ++i_;
    } else {
      fail("expected a value");
    }
    if (peek() == '.') {
      ++i_;
      if (!is_digit(peek())) fail("expected a digit after '.'");
      while (is_digit(peek())) ++i_;
    }
    if (peek() == 'e' || peek() == 'E') {
      ++i_;
      if (peek() == '+' || peek() == '-') ++i_;
      if (!is_digit(peek())) fail("expected a digit in the exponent");
      while (is_digit(peek())) ++i_;
    }
  }

  std::string_view t_;
  std::size_t i_ = 0;
};

}  // namespace

std::vector<std::pair<std::string_view, std::string_view>> json_object_members(std::string_view text) {
  return Checker(text).top_object();
}

}  // namespace needlesteer::nn
