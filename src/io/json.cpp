#include "io/json.hpp"
#include "core/layers.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <set>

namespace needlesteer::io {

// ---- text ------------------------------------------------------------------------------------

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  if (x == 0.0) return "0";
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

namespace {

bool holds_container(const Json& v) {
  for (const auto& e : v)
    if (e.is_structured() && !e.empty()) return true;
  return false;
}

void write(const Json& v, JsonLayout layout, int depth, std::string& out) {
  if (v.is_number_float()) {
    out += json_number(v.get<double>());
    return;
  }
  if (!v.is_structured()) {
    out += v.dump(-1, ' ', false, Json::error_handler_t::replace);
    return;
  }
  const bool object = v.is_object();
  if (v.empty()) {
    out += object ? "{}" : "[]";
    return;
  }
  const bool lines = layout == JsonLayout::kIndented && holds_container(v);
  const bool spaced = layout != JsonLayout::kCompact;
  out += object ? '{' : '[';
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ',';
    if (lines) {
      out += '\n';
      out.append(2 * static_cast<std::size_t>(depth + 1), ' ');
    } else if (!first && spaced) {
      out += ' ';
    }
    first = false;
    if (object) {
      out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace);
      out += spaced ? ": " : ":";
    }
    write(it.value(), layout, depth + 1, out);
  }
  if (lines) {
    out += '\n';
    out.append(2 * static_cast<std::size_t>(depth), ' ');
  }
  out += object ? '}' : ']';
}

}  // namespace

std::string json_text(const Json& value, JsonLayout layout) {
  std::string out;
  write(value, layout, 0, out);
  return out;
}

// ---- parsing ---------------------------------------------------------------------------------

namespace {

constexpr int kMaxDepth = 256;

// Walks a char range and records in `*reach` how far the parser has read: the SAX events carry
// no offsets, and the members' verbatim text needs them.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char** reach) : p_(p), reach_(reach) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    *reach_ = ++p_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }

 private:
  const char* p_;
  const char** reach_;
};

// The first pass: syntax (nlohmann's parser), depth, names given twice, and where each top-level
// member's value starts and ends. The lexer reads nothing past a closing quote, bracket or brace,
// or past a literal, before the event that token raises; a number it ends by reading one byte
// beyond, so a number's end is found by its characters instead.
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text), reach_(text.data()) {}

  bool run() {
    CountingIterator first(text_.data(), &reach_), last(text_.data() + text_.size(), &reach_);
    return Json::sax_parse(first, last, this);
  }

  bool null() { return scalar(false); }
  bool boolean(bool) { return scalar(false); }
  bool number_integer(Json::number_integer_t) { return scalar(true); }
  bool number_unsigned(Json::number_unsigned_t) { return scalar(true); }
  bool number_float(Json::number_float_t, const std::string&) { return scalar(true); }
  bool string(std::string&) { return scalar(false); }
  bool binary(Json::binary_t&) { return scalar(false); }

  bool start_object(std::size_t) { return open(true); }
  bool start_array(std::size_t) { return open(false); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& name) {
    if (!names_.back().insert(name).second)
      return fail(at(), "the name " + Json(name).dump(-1, ' ', false, Json::error_handler_t::replace) +
                            " is given twice in one object");
    if (depth_ == 1 && top_is_object()) {  // a top-level member: its value starts after the ':'
      member_ = name;
      std::size_t i = at();
      while (i < text_.size() &&
             (text_[i] == ' ' || text_[i] == '\t' || text_[i] == '\n' || text_[i] == '\r' || text_[i] == ':'))
        ++i;
      value_start_ = i;
    }
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const Json::exception& e) {
    std::string what = e.what();
    if (const auto close = what.find("] "); what.starts_with("[json.exception.") && close != std::string::npos)
      what.erase(0, close + 2);
    return fail(position, what);
  }

  std::vector<std::pair<std::string, std::string_view>> members;
  std::size_t error_offset = 0;
  std::string error;

 private:
  std::size_t at() const { return static_cast<std::size_t>(reach_ - text_.data()); }

  bool fail(std::size_t offset, std::string what) {
    if (error.empty()) {
      error_offset = offset;
      error = std::move(what);
    }
    return false;
  }

  bool open(bool object) {
    if (depth_ == kMaxDepth) return fail(at(), "nested deeper than " + std::to_string(kMaxDepth));
    ++depth_;
    if (object) {
      names_.emplace_back();
      object_depths_.push_back(depth_);
    }
    return true;
  }

  bool close() {
    if (!object_depths_.empty() && object_depths_.back() == depth_) {
      names_.pop_back();
      object_depths_.pop_back();
    }
    --depth_;
    if (depth_ == 1 && top_is_object()) member_done(at());
    return true;
  }

  bool scalar(bool number) {
    if (depth_ != 1 || !top_is_object()) return true;
    std::size_t end = at();
    if (number) {
      end = value_start_;
      while (end < text_.size() && text_[end] != '\0' && std::strchr("+-.eE0123456789", text_[end])) ++end;
    }
    member_done(end);
    return true;
  }

  bool top_is_object() const { return !object_depths_.empty() && object_depths_.front() == 1; }

  void member_done(std::size_t end) { members.emplace_back(member_, text_.substr(value_start_, end - value_start_)); }

  std::string_view text_;
  const char* reach_;
  int depth_ = 0;
  std::vector<std::set<std::string>> names_;  // per open object
  std::vector<int> object_depths_;            // the depth of each open object
  std::string member_;
  std::size_t value_start_ = 0;
};

}  // namespace

JsonDocument parse_json(std::string_view text) {
  Scanner scan(text);
  if (!scan.run()) throw JsonSyntaxError(scan.error_offset, scan.error.empty() ? "not JSON" : scan.error);
  JsonDocument doc;
  try {
    doc.value = Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {  // the scan above accepted it: the two parsers disagree
    throw JsonSyntaxError(0, e.what());
  }
  doc.members = std::move(scan.members);
  return doc;
}

}  // namespace needlesteer::io
