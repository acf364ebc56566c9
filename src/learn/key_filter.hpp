#pragma once
#include "core/layers.hpp"
// A section body restricted to one of its keys, so list keys (which ConfigVisitor cannot visit)
// can be written and documented between the scalar keys of their section.
#include <string>

#include "learn/training_config.hpp"

namespace needlesteer::learn {

/// Forwards to `inner` only the visits of key `only` (a nested section as a whole).
class KeyFilter final : public ConfigVisitor {
 public:
  KeyFilter(ConfigVisitor& inner, std::string_view only) : inner_(inner), only_(only) {}
  void quantity(std::string_view k, double& v, Dimension d, Bounds b, Doc doc) override {
    if (k == only_) inner_.quantity(k, v, d, b, doc);
  }
  void vector3(std::string_view k, Vec3& v, Dimension d, Doc doc) override {
    if (k == only_) inner_.vector3(k, v, d, doc);
  }
  void integer(std::string_view k, int& v, Bounds b, Doc doc) override {
    if (k == only_) inner_.integer(k, v, b, doc);
  }
  void seed(std::string_view k, unsigned long long& v, Doc doc) override {
    if (k == only_) inner_.seed(k, v, doc);
  }
  void flag(std::string_view k, bool& v, Doc doc) override {
    if (k == only_) inner_.flag(k, v, doc);
  }
  void text(std::string_view k, std::string& v, Doc doc) override {
    if (k == only_) inner_.text(k, v, doc);
  }
  void choice(std::string_view k, std::string& v, std::initializer_list<std::string_view> o, Doc doc) override {
    if (k == only_) inner_.choice(k, v, o, doc);
  }
  void section(std::string_view k, Doc doc, const std::function<void(ConfigVisitor&)>& body) override {
    if (k == only_) inner_.section(k, doc, body);
  }

 private:
  ConfigVisitor& inner_;
  std::string only_;
};

/// `body` restricted to `key`.
inline SectionBody only_key(const SectionBody& body, std::string key) {
  return [body, key](ConfigVisitor& v) {
    KeyFilter f(v, key);
    body(f);
  };
}

}  // namespace needlesteer::learn
