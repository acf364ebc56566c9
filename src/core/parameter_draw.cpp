#include "core/parameter_draw.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace needlesteer {
namespace {

// FNV-1a of the key path: the key's own stream (io/hash.hpp's function; core cannot see io).
std::uint64_t key_hash(const std::string& key) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : key) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// An index in [0, n) from a uniform number in [0, 1).
std::size_t pick(Rng& rng, std::size_t n) {
  const auto i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(n));
  return i < n ? i : n - 1;
}

// Sets the drawn values into the fields at the drawn paths.
class DrawSetter final : public ConfigVisitor {
 public:
  DrawSetter(const ParameterDraws& draws, std::uint64_t seed, std::string prefix, std::vector<DrawnValue>& out)
      : draws_(draws), seed_(seed), prefix_(std::move(prefix)), out_(out) {}

  void quantity(std::string_view key, double& value, Dimension, Bounds, Doc) override {
    if (const auto x = drawn(key, 1)) value = (*x)[0];
  }
  void vector3(std::string_view key, Vec3& value, Dimension, Doc) override {
    if (const auto x = drawn(key, 3)) value = Vec3((*x)[0], (*x)[1], (*x)[2]);
  }
  void integer(std::string_view key, int& value, Bounds, Doc) override {
    if (const auto x = drawn(key, 1)) value = static_cast<int>(std::lround((*x)[0]));
  }
  void seed(std::string_view, unsigned long long&, Doc) override {}
  void flag(std::string_view, bool&, Doc) override {}
  void text(std::string_view, std::string&, Doc) override {}
  void choice(std::string_view, std::string&, std::initializer_list<std::string_view>, Doc) override {}
  void text_list(std::string_view, std::vector<std::string>&, ListItems, std::span<const std::string>, Doc) override {}
  void integer_list(std::string_view, std::vector<int>&, ListItems, Bounds, Doc) override {}
  void section(std::string_view key, Doc, const std::function<void(ConfigVisitor&)>& body) override {
    DrawSetter inner(draws_, seed_, prefix_ + std::string(key) + ".", out_);
    body(inner);
  }

 private:
  std::optional<std::vector<double>> drawn(std::string_view key, int width) {
    const std::string path = prefix_ + std::string(key);
    const auto it = draws_.find(path);
    if (it == draws_.end()) return std::nullopt;
    if (it->second.width != width)
      throw std::logic_error("parameter draw of " + path + " has the wrong width for its key");
    Rng rng = parameter_rng(seed_, path);
    std::vector<double> x = it->second.draw(rng);
    if (width == 1) {
      out_.push_back({path, x[0]});
    } else {
      for (int k = 0; k < width; ++k) out_.push_back({path + "[" + std::to_string(k) + "]", x[k]});
    }
    return x;
  }

  const ParameterDraws& draws_;
  std::uint64_t seed_;
  std::string prefix_;
  std::vector<DrawnValue>& out_;
};

}  // namespace

std::vector<double> ParameterDraw::draw(Rng& rng) const {
  const auto w = static_cast<std::size_t>(width);
  std::vector<double> x(w);
  switch (kind) {
    case DrawKind::kUniform:
      for (std::size_t k = 0; k < w; ++k) {
        const double lo = values[k], hi = values[w + k];
        x[k] = integer ? lo + static_cast<double>(pick(rng, static_cast<std::size_t>(hi - lo) + 1))
                       : lo + (hi - lo) * rng.uniform();
      }
      break;
    case DrawKind::kLogUniform:
      for (std::size_t k = 0; k < w; ++k)
        x[k] = std::exp(std::log(values[k]) + (std::log(values[w + k]) - std::log(values[k])) * rng.uniform());
      break;
    case DrawKind::kChoice: {
      const std::size_t i = pick(rng, values.size() / w);
      for (std::size_t k = 0; k < w; ++k) x[k] = values[i * w + k];
      break;
    }
    case DrawKind::kUnitVector: {
      // Three independent normals, normalized: uniform on the sphere (Muller 1959).
      double n = 0.0;
      while (!(n > 1e-12)) {
        n = 0.0;
        for (std::size_t k = 0; k < w; ++k) {
          x[k] = rng.normal();
          n += x[k] * x[k];
        }
      }
      for (double& c : x) c /= std::sqrt(n);
      break;
    }
  }
  return x;
}

Rng parameter_rng(std::uint64_t trial_seed, const std::string& key) {
  std::uint64_t x = trial_seed ^ key_hash(key);
  return Rng(splitmix64(x));
}

std::vector<DrawnValue> apply_parameter_draws(const std::function<void(ConfigVisitor&)>& body,
                                              const ParameterDraws& draws, std::uint64_t trial_seed) {
  std::vector<DrawnValue> out;
  if (draws.empty()) return out;
  DrawSetter setter(draws, trial_seed, "", out);
  body(setter);
  return out;
}

}  // namespace needlesteer
