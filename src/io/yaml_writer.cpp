#include "io/yaml_writer.hpp"
#include "core/layers.hpp"

#include "core/parameter_draw.hpp"
#include "io/value_text.hpp"

namespace needlesteer::io {
namespace {

class Writer final : public ConfigVisitor {
 public:
  Writer(std::string& out, int indent, std::string prefix, const FlatValues* baseline, FlatValues* flat,
         const ParameterDraws* draws)
      : out_(out),
        pad_(static_cast<std::size_t>(indent), ' '),
        indent_(indent),
        prefix_(std::move(prefix)),
        baseline_(baseline),
        flat_(flat),
        draws_(draws) {}

  void parameter_draws(ParameterDraws& draws) override { draws_ = &draws; }

  void quantity(std::string_view key, double& value, Dimension dim, Bounds, Doc) override {
    leaf(key, format_number(value), si_unit(dim));
  }
  void vector3(std::string_view key, Vec3& value, Dimension dim, Doc) override {
    leaf(key, format_vector3(value), si_unit(dim));
  }
  void integer(std::string_view key, int& value, Bounds, Doc) override { leaf(key, std::to_string(value), ""); }
  void seed(std::string_view key, unsigned long long& value, Doc) override { leaf(key, std::to_string(value), ""); }
  void flag(std::string_view key, bool& value, Doc) override { leaf(key, value ? "true" : "false", ""); }
  void text(std::string_view key, std::string& value, Doc) override { leaf(key, yaml_string(value), ""); }
  void choice(std::string_view key, std::string& value, std::initializer_list<std::string_view>, Doc) override {
    leaf(key, yaml_string(value), "");
  }
  void text_list(std::string_view key, std::vector<std::string>& value, ListItems, std::span<const std::string>,
                 Doc) override {
    std::vector<std::string> items;
    for (const auto& x : value) items.push_back(yaml_string(x));
    leaf(key, format_list(items), "");
  }
  void integer_list(std::string_view key, std::vector<int>& value, ListItems, Bounds, Doc) override {
    std::vector<std::string> items;
    for (const int x : value) items.push_back(std::to_string(x));
    leaf(key, format_list(items), "");
  }
  void section(std::string_view key, Doc, const std::function<void(ConfigVisitor&)>& body) override {
    std::string inner;
    Writer child(inner, indent_ + 2, prefix_ + std::string(key) + ".", baseline_, flat_, draws_);
    body(child);
    if (inner.empty()) {
      if (!baseline_) out_ += pad_ + std::string(key) + ": {}\n";
      return;
    }
    out_ += pad_ + std::string(key) + ":\n" + inner;
  }

 private:
  void leaf(std::string_view key, std::string text, std::string_view unit) {
    const std::string path = prefix_ + std::string(key);
    if (draws_) {  // a value drawn per trial: its distribution stands for the value
      if (const auto it = draws_->find(path); it != draws_->end()) text = format_draw(it->second);
    }
    if (flat_) (*flat_)[path] = text;
    if (baseline_) {
      const auto it = baseline_->find(path);
      if (it != baseline_->end() && it->second == text) return;
    }
    out_ += pad_ + std::string(key) + ": " + text;
    if (!unit.empty()) out_ += "  # " + std::string(unit);
    out_ += "\n";
  }

  std::string& out_;
  std::string pad_;
  int indent_;
  std::string prefix_;
  const FlatValues* baseline_;
  FlatValues* flat_;
  const ParameterDraws* draws_;
};

}  // namespace

std::string write_yaml(const VisitBody& body, int indent, const FlatValues* baseline, FlatValues* flat) {
  std::string out;
  Writer w(out, indent, "", baseline, flat, nullptr);
  body(w);
  return out;
}

}  // namespace needlesteer::io
