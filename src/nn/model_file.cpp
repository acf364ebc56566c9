#include "nn/model_file.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>

#include "core/error.hpp"
#include "core/quoted_text.hpp"
#include "core/text.hpp"
#include "io/file.hpp"
#include "io/hash.hpp"
#include "io/json.hpp"

namespace needlesteer::nn {

static_assert(std::endian::native == std::endian::little,
              "the model file is little-endian and read with memcpy: add byte swaps for this host");

namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'N', 'S', 'M', 'O', 'D', 'E', 'L', '\0'};
constexpr std::size_t kPreambleBytes = 16;  // magic, format_version, header_bytes
constexpr char kFormatName[] = "needlesteer-model";
constexpr int kMaxWidth = 1 << 16;  // keeps every size and byte count far from overflow
constexpr int kMaxLayers = 1024;
constexpr std::size_t kTensorAlign = 8;  // payload offsets: a float64 never straddles 8 bytes

using Shape = std::vector<std::int64_t>;

template <class Int>
std::string shape_text(const std::vector<Int>& s) {
  std::string t = "[";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + "]";
}

std::string hex_bytes(const unsigned char* p, std::size_t n) {
  std::string t;
  for (std::size_t i = 0; i < n; ++i) {
    char buf[4];
    std::snprintf(buf, sizeof buf, i ? " %02X" : "%02X", p[i]);
    t += buf;
  }
  return t;
}

std::string number_text(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);  // shortest exact text
}

void check_architecture(const Architecture& a, const std::string& where) {
  if (a.input_size != kPaperInputs && a.input_size != kNeedleFrameInputs && a.input_size != kNeedleFrameRefInputs)
    throw InputError(where, "input size " + std::to_string(a.input_size) + ", expected " +
                                std::to_string(kPaperInputs) + " (layout paper), " +
                                std::to_string(kNeedleFrameInputs) + " (layout needle-frame) or " +
                                std::to_string(kNeedleFrameRefInputs) + " (layout needle-frame-ref)");
  if (a.output_size != kModelOutputs)
    throw InputError(where,
                     "output size " + std::to_string(a.output_size) + ", expected " + std::to_string(kModelOutputs));
  auto check_width = [&](int w, const std::string& what) {
    if (w < 1 || w > kMaxWidth)
      throw InputError(where, what + " " + std::to_string(w) + " is not in [1, " + std::to_string(kMaxWidth) + "]");
  };
  if (a.kind == NetworkKind::kFcn) {
    if (a.hidden.empty() || a.hidden.size() > static_cast<std::size_t>(kMaxLayers))
      throw InputError(where, "architecture fcn has " + std::to_string(a.hidden.size()) +
                                  " hidden layers, expected 1 to " + std::to_string(kMaxLayers));
    for (const int w : a.hidden) check_width(w, "hidden width");
  } else {
    check_width(a.width, "rfcn width");
    if (a.blocks < 0 || a.blocks > kMaxLayers)
      throw InputError(
          where, "rfcn blocks " + std::to_string(a.blocks) + " is not in [0, " + std::to_string(kMaxLayers) + "]");
  }
}

std::string names_text(const std::vector<std::string>& names) {
  std::string t = "[";
  for (std::size_t i = 0; i < names.size(); ++i) t += (i ? ", " : "") + names[i];
  return t + "]";
}

// The input and output names must be one layout's (nn/input_layout.hpp), all of it.
void check_layout(const ModelFile& m, const std::string& where) {
  if (layout_of(m.inputs, m.outputs)) return;
  std::string known;
  for (const InputLayout l : kAllLayouts)
    known += std::string(known.empty() ? "" : "; ") + std::string(layout_name(l)) + ": " +
             names_text(layout_input_names(l)) + " -> " + names_text(layout_output_names(l));
  throw InputError(where, "inputs " + names_text(m.inputs) + " -> outputs " + names_text(m.outputs) +
                              " are not a layout this program knows (" + known + ")");
}

// The scalers, after the weights in the payload.
std::vector<std::pair<std::string, std::vector<int>>> scaler_tensors(const Architecture& a) {
  return {{"input_mean", {a.input_size}},
          {"input_scale", {a.input_size}},
          {"output_mean", {a.output_size}},
          {"output_scale", {a.output_size}}};
}

// The guard's tensors of K clusters, after the scalers (format version 2).
std::vector<std::pair<std::string, std::vector<int>>> guard_tensors(const Architecture& a, int k) {
  return {{"guard_mean", {k, a.input_size}}, {"guard_whitening", {k * a.input_size, a.input_size}}};
}

void check_guard(const InputGuard& g, int n, const std::string& where) {
  const Eigen::Index k = g.means.rows();
  if (k < 1 || k > kMaxWidth)
    throw InputError(where, "the guard has " + std::to_string(k) + " clusters, expected 1 or more");
  if (g.means.cols() != n || g.whitening.rows() != k * n || g.whitening.cols() != n)
    throw InputError(where, "the guard is for " + std::to_string(g.means.cols()) + " inputs (whitening " +
                                std::to_string(g.whitening.rows()) + " x " + std::to_string(g.whitening.cols()) +
                                " for " + std::to_string(k) + " clusters), the network has " + std::to_string(n));
  if (!g.means.allFinite() || !g.whitening.allFinite())
    throw InputError(where, "the guard holds a value that is not finite");
  if (!(g.threshold > 0.0 && std::isfinite(g.threshold)))
    throw InputError(where, "the guard's threshold is " + number_text(g.threshold) + ", expected > 0");
}

void check_scaler(const StandardScaler& s, int n, const std::string& name, const std::string& where) {
  if (s.mean.size() != n || s.scale.size() != n)
    throw InputError(where, name + " has " + std::to_string(s.mean.size()) + " means and " +
                                std::to_string(s.scale.size()) + " scales, expected " + std::to_string(n));
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(s.mean[i])) throw InputError(where, name + " mean[" + std::to_string(i) + "] is not finite");
    if (!(std::isfinite(s.scale[i]) && s.scale[i] > 0.0))
      throw InputError(where, name + " scale[" + std::to_string(i) + "] is " + number_text(s.scale[i]) +
                                  ", a scale must be positive and finite");
  }
}

// ---- reading ---------------------------------------------------------------------------------

// A model file is at most this large (the shipped FCN is 2.1 MB): a study naming /dev/zero or a
// huge file as its model is refused instead of read until memory runs out.
constexpr std::size_t kMaxModelBytes = 256u << 20;

std::uint32_t read_u32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The header, parsed; the provenance is also kept as the exact text the file holds.
class Header {
 public:
  Header(std::string_view text, std::string where) : where_(std::move(where)) {
    try {
      doc_ = parse_json(text);
    } catch (const JsonSyntaxError& e) {
      throw InputError(where_,
                       "the header is not a JSON object: at byte " + std::to_string(e.offset()) + ": " + e.what());
    }
    if (!doc_.value.is_object()) throw InputError(where_, "the header is not a JSON object");
  }

  const Json& node(const char* name) const {
    const auto it = doc_.value.find(name);
    if (it == doc_.value.end()) throw InputError(where_, std::string("the header has no \"") + name + "\"");
    return *it;
  }

  bool has(const char* name) const { return doc_.value.find(name) != doc_.value.end(); }

  std::string_view text(const char* name) const {
    for (const auto& [k, v] : doc_.members)
      if (k == name) return v;
    throw InputError(where_, std::string("the header has no \"") + name + "\"");
  }

 private:
  std::string where_;
  JsonDocument doc_;
};

// Typed access to a header value; `field` names it in messages (architecture.hidden).
class Field {
 public:
  Field(const Json& node, std::string field, const std::string& where)
      : n_(node), field_(std::move(field)), where_(where) {}

  Field operator[](const char* key) const {
    if (!n_.is_object()) fail("is not an object");
    const auto it = n_.find(key);
    if (it == n_.end()) throw InputError(where_, "header field " + field_ + "." + key + " is missing");
    return Field(*it, field_ + "." + key, where_);
  }
  std::size_t size() const { return n_.size(); }
  const std::string& where() const { return where_; }
  Field at(std::size_t i) const { return Field(n_[i], field_ + "[" + std::to_string(i) + "]", where_); }

  std::int64_t integer() const {
    if (n_.is_number_unsigned()) {
      const auto v = n_.get<std::uint64_t>();
      if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) fail("is too large");
      return static_cast<std::int64_t>(v);
    }
    if (!n_.is_number_integer()) fail("is not an integer");
    return n_.get<std::int64_t>();
  }
  std::string string() const {
    if (!n_.is_string()) fail("is not a string");
    return n_.get<std::string>();
  }
  double number() const {
    if (!n_.is_number()) fail("is not a number");
    const double v = n_.get<double>();
    if (!std::isfinite(v)) fail("is not finite");
    return v;
  }
  bool has(const char* key) const { return n_.is_object() && n_.find(key) != n_.end(); }
  Field list() const {
    if (!n_.is_array()) fail("is not a list");
    return *this;
  }
  template <class Int>
  std::vector<Int> integers(std::int64_t lo, std::int64_t hi) const {
    list();
    std::vector<Int> v;
    for (std::size_t i = 0; i < size(); ++i) {
      const std::int64_t x = at(i).integer();
      if (x < lo || x > hi)
        at(i).fail("is " + std::to_string(x) + ", not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      v.push_back(static_cast<Int>(x));
    }
    return v;
  }
  std::vector<std::string> strings() const {
    list();
    std::vector<std::string> v;
    for (std::size_t i = 0; i < size(); ++i) v.push_back(at(i).string());
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(where_, "header field " + field_ + " " + what);
  }

 private:
  const Json& n_;
  std::string field_;
  const std::string& where_;
};

int int_in(const Field& f, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = f.integer();
  if (v < lo || v > hi)
    f.fail("is " + std::to_string(v) + ", not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

Architecture read_architecture(const Field& a) {
  Architecture arch;
  const std::string kind = a["kind"].string();
  if (kind == network_kind_name(NetworkKind::kFcn)) arch.kind = NetworkKind::kFcn;
  else if (kind == network_kind_name(NetworkKind::kRfcn)) arch.kind = NetworkKind::kRfcn;
  else throw InputError(a.where(), "architecture kind " + json_quote(kind) + " is not fcn or rfcn");
  // Sizes are read loosely here and judged by check_architecture, for one message per problem.
  constexpr std::int64_t kBig = 1LL << 30;
  arch.input_size = int_in(a["input_size"], -kBig, kBig);
  arch.output_size = int_in(a["output_size"], -kBig, kBig);
  if (arch.kind == NetworkKind::kFcn) {
    arch.hidden = a["hidden"].integers<int>(-kBig, kBig);
  } else {
    arch.hidden.clear();
    arch.width = int_in(a["width"], -kBig, kBig);
    arch.blocks = int_in(a["blocks"], -kBig, kBig);
  }
  return arch;
}

struct TensorEntry {
  std::string dtype;
  Shape shape;
  std::size_t offset = 0, bytes = 0;
};

std::size_t dtype_bytes(const std::string& dtype) { return dtype == "float32" ? 4 : dtype == "float64" ? 8 : 0; }

std::map<std::string, TensorEntry> read_tensor_table(const Field& list, std::size_t payload_bytes,
                                                     const std::string& where) {
  std::map<std::string, TensorEntry> table;
  list.list();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Field t = list.at(i);
    const std::string name = t["name"].string();
    TensorEntry e;
    e.dtype = t["dtype"].string();
    const std::size_t elem = dtype_bytes(e.dtype);
    if (!elem)
      throw InputError(where, "tensor " + name + " has dtype " + json_quote(e.dtype) + ", expected float32 or float64");
    // Every extent is bounded by the payload, so the products below cannot overflow.
    const auto limit = static_cast<std::int64_t>(payload_bytes);
    e.shape = t["shape"].integers<std::int64_t>(0, limit);
    const std::int64_t offset = t["offset"].integer();
    if (offset < 0 || offset > limit)
      throw InputError(where, "tensor " + name + " has offset " + std::to_string(offset) + ", outside the " +
                                  std::to_string(payload_bytes) + "-byte payload");
    e.offset = static_cast<std::size_t>(offset);
    std::size_t count = 1;
    for (const std::int64_t d : e.shape) {
      if (d != 0 && count > payload_bytes / static_cast<std::size_t>(d)) {
        count = payload_bytes + 1;
        break;
      }
      count *= static_cast<std::size_t>(d);
    }
    e.bytes = count * elem;
    if (count > payload_bytes || e.offset + e.bytes > payload_bytes)
      throw InputError(where, "tensor " + name + " of shape " + shape_text(e.shape) + " at offset " +
                                  std::to_string(e.offset) + " runs past the " + std::to_string(payload_bytes) +
                                  "-byte payload");
    if (!table.emplace(name, std::move(e)).second) throw InputError(where, "tensor " + name + " is listed twice");
  }
  return table;
}

// Finds, checks (dtype, shape) and returns the entry of one expected tensor.
const TensorEntry& expected_entry(const std::map<std::string, TensorEntry>& table, const std::string& name,
                                  const std::vector<int>& shape, const char* dtype, const std::string& where) {
  const auto it = table.find(name);
  if (it == table.end()) throw InputError(where, "missing tensor " + name);
  const TensorEntry& e = it->second;
  if (e.dtype != dtype) throw InputError(where, "tensor " + name + " has dtype " + e.dtype + ", expected " + dtype);
  if (!std::equal(e.shape.begin(), e.shape.end(), shape.begin(), shape.end()))
    throw InputError(where, "tensor " + name + " has shape " + shape_text(e.shape) + ", expected " + shape_text(shape));
  return e;
}

// ---- writing ---------------------------------------------------------------------------------

// The (rows, cols) of a stored matrix as the file's shape: biases (n x 1) are 1-D.
bool shape_matches(const Weights::mapped_type& m, const std::vector<int>& shape) {
  if (shape.size() == 1) return m.rows() == shape[0] && m.cols() == 1;
  return shape.size() == 2 && m.rows() == shape[0] && m.cols() == shape[1];
}

std::string matrix_shape_text(const Weights::mapped_type& m, const std::vector<int>& expected) {
  if (expected.size() == 1 && m.cols() == 1) return shape_text(std::vector<Eigen::Index>{m.rows()});
  return shape_text(std::vector<Eigen::Index>{m.rows(), m.cols()});
}

void append_le_u32(std::string& out, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

}  // namespace

std::string_view network_kind_name(NetworkKind kind) { return kind == NetworkKind::kFcn ? "fcn" : "rfcn"; }

// ---- scaler ----------------------------------------------------------------------------------

StandardScaler StandardScaler::fit(const Eigen::MatrixXd& data) {
  if (data.rows() == 0) throw InputError("StandardScaler", "fit on 0 rows");
  const auto n = static_cast<double>(data.rows());
  StandardScaler s;
  s.mean = data.colwise().mean().transpose();
  const Eigen::VectorXd var = (data.rowwise() - s.mean.transpose()).array().square().colwise().mean().transpose();
  s.scale = var.array().sqrt();
  // A constant column: scikit-learn's test (_is_constant_feature), a variance within rounding
  // of zero, so that a column of 0.1s (mean not exactly 0.1) also gets scale 1.
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (Eigen::Index j = 0; j < s.scale.size(); ++j) {
    const double bound = n * eps * var[j] + std::pow(n * s.mean[j] * eps, 2);
    if (var[j] <= bound || s.scale[j] == 0.0) s.scale[j] = 1.0;
  }
  return s;
}

Eigen::VectorXd StandardScaler::transform(const Eigen::VectorXd& x) const {
  NS_CHECK(x.size() == mean.size() && x.size() == scale.size(), "StandardScaler::transform: size mismatch");
  return (x - mean).cwiseQuotient(scale);
}

Eigen::VectorXd StandardScaler::inverse(const Eigen::VectorXd& z) const {
  NS_CHECK(z.size() == mean.size() && z.size() == scale.size(), "StandardScaler::inverse: size mismatch");
  return mean + scale.cwiseProduct(z);
}

// ---- layout ----------------------------------------------------------------------------------

const std::vector<std::string>& default_input_names() { return layout_input_names(InputLayout::kPaper); }

const std::vector<std::string>& default_output_names() { return layout_output_names(InputLayout::kPaper); }

InputLayout model_layout(const ModelFile& model) {
  const auto layout = layout_of(model.inputs, model.outputs);
  if (!layout) check_layout(model, "model");
  return *layout;
}

std::vector<std::pair<std::string, std::vector<int>>> expected_tensors(const Architecture& a) {
  std::vector<std::pair<std::string, std::vector<int>>> t;
  auto linear = [&](const std::string& name, int out, int in) {
    t.push_back({name + ".weight", {out, in}});
    t.push_back({name + ".bias", {out}});
  };
  int last = a.input_size;
  if (a.kind == NetworkKind::kFcn) {
    for (std::size_t k = 0; k < a.hidden.size(); ++k) {
      linear("hidden." + std::to_string(k), a.hidden[k], last);
      last = a.hidden[k];
    }
  } else {
    linear("inp", a.width, last);
    for (int k = 0; k < a.blocks; ++k) {
      linear("blocks." + std::to_string(k) + ".fc1", a.width, a.width);
      linear("blocks." + std::to_string(k) + ".fc2", a.width, a.width);
    }
    last = a.width;
  }
  linear("out", a.output_size, last);
  return t;
}

// ---- file ------------------------------------------------------------------------------------

ModelFile read_model_file(const fs::path& path) {
  const std::string where = path.string();
  const std::string file = read_input_file(path, "model file", kMaxModelBytes);
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  const std::size_t size = file.size();

  // Compared as views: an empty file has no data pointer to hand memcmp (UB even for 0 bytes).
  const std::size_t magic_n = std::min<std::size_t>(size, sizeof kMagic);
  if (std::string_view(file).substr(0, magic_n) != std::string_view(kMagic, magic_n))
    throw InputError(where, "not a needlesteer model file (magic " + hex_bytes(bytes, magic_n) + ", expected " +
                                hex_bytes(reinterpret_cast<const unsigned char*>(kMagic), 8) + ")");
  if (size < kPreambleBytes)
    throw InputError(where, "truncated: " + std::to_string(size) + " bytes, shorter than the " +
                                std::to_string(kPreambleBytes) + "-byte preamble");
  const std::uint32_t version = read_u32(bytes + 8);
  if (version > kModelFormatVersion)
    throw InputError(where, "format version " + std::to_string(version) + " is newer than this program reads (" +
                                std::to_string(kModelFormatVersion) + ")");
  if (version == 0) throw InputError(where, "format version 0 does not exist");
  const std::size_t header_bytes = read_u32(bytes + 12);
  if (size < kPreambleBytes + header_bytes)
    throw InputError(where, "truncated: " + std::to_string(size) + " bytes, the " + std::to_string(header_bytes) +
                                "-byte header alone needs " + std::to_string(kPreambleBytes + header_bytes));

  const Header header(std::string_view(file).substr(kPreambleBytes, header_bytes), where);
  const Field format(header.node("format"), "format", where);
  if (format.string() != kFormatName)
    throw InputError(where, "header format " + json_quote(format.string()) + " is not " + kFormatName);
  const Field header_version(header.node("format_version"), "format_version", where);
  if (header_version.integer() != version)
    throw InputError(where, "header format_version " + std::to_string(header_version.integer()) +
                                " differs from the file's " + std::to_string(version));

  // Size and hash first: nothing else in a damaged file can be trusted.
  const Field payload_field(header.node("payload_bytes"), "payload_bytes", where);
  const std::int64_t payload_declared = payload_field.integer();
  if (payload_declared < 0) payload_field.fail("is negative");
  const auto payload_bytes = static_cast<std::size_t>(payload_declared);
  const std::size_t expected_size = kPreambleBytes + header_bytes + payload_bytes;
  if (size < expected_size)
    throw InputError(where,
                     "truncated: " + std::to_string(size) + " bytes, the header says " + std::to_string(expected_size));
  if (size > expected_size)
    throw InputError(
        where, "trailing bytes: " + std::to_string(size) + " bytes, the header says " + std::to_string(expected_size));
  const unsigned char* payload = bytes + kPreambleBytes + header_bytes;
  std::string declared_hash = Field(header.node("payload_fnv1a64"), "payload_fnv1a64", where).string();
  std::transform(declared_hash.begin(), declared_hash.end(), declared_hash.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string actual_hash = content_hash_hex(std::string_view(file).substr(kPreambleBytes + header_bytes));
  if (declared_hash != actual_hash)
    throw InputError(
        where, "payload hash mismatch: the header says " + declared_hash + ", the payload hashes to " + actual_hash);

  ModelFile m;
  m.arch = read_architecture(Field(header.node("architecture"), "architecture", where));
  check_architecture(m.arch, where);
  m.inputs = Field(header.node("inputs"), "inputs", where).strings();
  m.outputs = Field(header.node("outputs"), "outputs", where).strings();
  if (static_cast<int>(m.inputs.size()) != m.arch.input_size)
    throw InputError(where, "inputs has " + std::to_string(m.inputs.size()) + " names, expected " +
                                std::to_string(m.arch.input_size));
  if (static_cast<int>(m.outputs.size()) != m.arch.output_size)
    throw InputError(where, "outputs has " + std::to_string(m.outputs.size()) + " names, expected " +
                                std::to_string(m.arch.output_size));
  check_layout(m, where);

  const auto table = read_tensor_table(Field(header.node("tensors"), "tensors", where), payload_bytes, where);
  const auto wanted = expected_tensors(m.arch);
  const auto scalers = scaler_tensors(m.arch);
  for (const auto& [name, shape] : wanted) {
    const TensorEntry& e = expected_entry(table, name, shape, "float32", where);
    Weights::mapped_type w(shape[0], shape.size() == 2 ? shape[1] : 1);
    std::memcpy(w.data(), payload + e.offset, e.bytes);  // row-major in the file and in w
    if (!w.allFinite()) throw InputError(where, "tensor " + name + " holds a value that is not finite");
    m.weights.emplace(name, std::move(w));
  }
  Eigen::VectorXd* scaler_dst[] = {&m.input_scaler.mean, &m.input_scaler.scale, &m.output_scaler.mean,
                                   &m.output_scaler.scale};
  for (std::size_t i = 0; i < scalers.size(); ++i) {
    const auto& [name, shape] = scalers[i];
    const TensorEntry& e = expected_entry(table, name, shape, "float64", where);
    scaler_dst[i]->resize(shape[0]);
    std::memcpy(scaler_dst[i]->data(), payload + e.offset, e.bytes);
  }
  const bool has_guard = header.has("guard");
  if (has_guard && version < 2)
    throw InputError(where, "a guard in a format version " + std::to_string(version) + " file (guards are version 2)");
  if (!has_guard && version >= 2) throw InputError(where, "format version 2 without a guard");
  std::vector<std::pair<std::string, std::vector<int>>> guards;
  if (has_guard) {
    const Field f(header.node("guard"), "guard", where);
    // "mahalanobis": one Gaussian, guard_mean [n] and guard_whitening [n, n] (files of 7f8ba44).
    const std::string kind = f["kind"].string();
    if (kind != "mahalanobis-clusters" && kind != "mahalanobis")
      f["kind"].fail("is " + json_quote(kind) + ", expected \"mahalanobis-clusters\"");
    const bool single = kind == "mahalanobis";
    const int k = single ? 1 : int_in(f["components"], 1, kMaxWidth);
    guards = guard_tensors(m.arch, k);
    if (single) guards[0].second = {m.arch.input_size};
    InputGuard g;
    g.threshold = f["threshold"].number();
    g.quantile = f["quantile"].number();
    g.margin = f["margin"].number();
    g.ridge = f["ridge"].number();
    g.train_rows = f["train_rows"].integer();
    g.validation_rows = f["validation_rows"].integer();
    using RowMajorD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const TensorEntry& em = expected_entry(table, guards[0].first, guards[0].second, "float64", where);
    RowMajorD mean(k, m.arch.input_size);
    std::memcpy(mean.data(), payload + em.offset, em.bytes);
    const TensorEntry& ew = expected_entry(table, guards[1].first, guards[1].second, "float64", where);
    RowMajorD w(static_cast<Eigen::Index>(k) * m.arch.input_size, m.arch.input_size);
    std::memcpy(w.data(), payload + ew.offset, ew.bytes);
    g.means = mean;
    g.whitening = w;
    check_guard(g, m.arch.input_size, where);
    m.guard = std::move(g);
  }
  for (const auto& [name, e] : table) {
    const std::string& tensor = name;  // (a lambda may not capture a structured binding before clang 16)
    const auto known = [&](const auto& list) {
      return std::any_of(list.begin(), list.end(), [&](const auto& t) { return t.first == tensor; });
    };
    if (!known(wanted) && !known(scalers) && !known(guards)) throw InputError(where, "unexpected tensor " + name);
  }
  check_scaler(m.input_scaler, m.arch.input_size, "input_scaler", where);
  check_scaler(m.output_scaler, m.arch.output_size, "output_scaler", where);

  if (!header.node("provenance").is_object()) throw InputError(where, "header field provenance is not an object");
  m.provenance_json = std::string(header.text("provenance"));
  m.payload_hash = actual_hash;
  return m;
}

void write_model_file(const fs::path& path, ModelFile& model) {
  const std::string where = path.string();
  const Architecture& a = model.arch;
  check_architecture(a, where);
  if (static_cast<int>(model.inputs.size()) != a.input_size)
    throw InputError(where, "inputs has " + std::to_string(model.inputs.size()) + " names, expected " +
                                std::to_string(a.input_size));
  if (static_cast<int>(model.outputs.size()) != a.output_size)
    throw InputError(where, "outputs has " + std::to_string(model.outputs.size()) + " names, expected " +
                                std::to_string(a.output_size));
  check_layout(model, where);
  check_scaler(model.input_scaler, a.input_size, "input_scaler", where);
  check_scaler(model.output_scaler, a.output_size, "output_scaler", where);
  if (model.guard) check_guard(*model.guard, a.input_size, where);
  const auto wanted = expected_tensors(a);
  for (const auto& [name, shape] : wanted) {
    const auto it = model.weights.find(name);
    if (it == model.weights.end()) throw InputError(where, "missing tensor " + name);
    if (!shape_matches(it->second, shape))
      throw InputError(where, "tensor " + name + " has shape " + matrix_shape_text(it->second, shape) + ", expected " +
                                  shape_text(shape));
    if (!it->second.allFinite()) throw InputError(where, "tensor " + name + " holds a value that is not finite");
  }
  for (const auto& entry : model.weights)
    if (std::none_of(wanted.begin(), wanted.end(), [&](const auto& t) { return t.first == entry.first; }))
      throw InputError(where, "unexpected tensor " + entry.first);
  const std::string_view provenance = trim(model.provenance_json, " \t\n\r");
  try {
    if (!parse_json(provenance).value.is_object()) throw JsonSyntaxError(0, "it is not an object");
  } catch (const JsonSyntaxError& e) {
    throw InputError(where, std::string("provenance_json is not a JSON object: ") + e.what());
  }

  // Payload: the weights in expected_tensors order, then the scalers, each 8-byte aligned.
  std::string payload;
  Json tensors = Json::array();
  auto add = [&](const std::string& name, const char* dtype, const std::vector<int>& shape, const void* data,
                 std::size_t n) {
    payload.resize((payload.size() + kTensorAlign - 1) / kTensorAlign * kTensorAlign, '\0');
    tensors.push_back({{"name", name}, {"dtype", dtype}, {"shape", shape}, {"offset", payload.size()}});
    payload.append(static_cast<const char*>(data), n);
  };
  for (const auto& [name, shape] : wanted) {
    const auto& w = model.weights.at(name);
    add(name, "float32", shape, w.data(), sizeof(float) * static_cast<std::size_t>(w.size()));
  }
  const Eigen::VectorXd* scaler_src[] = {&model.input_scaler.mean, &model.input_scaler.scale, &model.output_scaler.mean,
                                         &model.output_scaler.scale};
  const auto scalers = scaler_tensors(a);
  for (std::size_t i = 0; i < scalers.size(); ++i)
    add(scalers[i].first, "float64", scalers[i].second, scaler_src[i]->data(),
        sizeof(double) * static_cast<std::size_t>(scaler_src[i]->size()));
  const std::uint32_t version = model.guard ? 2 : 1;
  Json guard;
  if (model.guard) {
    const InputGuard& g = *model.guard;
    const auto gt = guard_tensors(a, g.components());
    using RowMajorD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const RowMajorD mean = g.means, w = g.whitening;
    add(gt[0].first, "float64", gt[0].second, mean.data(), sizeof(double) * static_cast<std::size_t>(mean.size()));
    add(gt[1].first, "float64", gt[1].second, w.data(), sizeof(double) * static_cast<std::size_t>(w.size()));
    guard = {{"kind", "mahalanobis-clusters"},
             {"components", g.components()},
             {"threshold", g.threshold},
             {"quantile", g.quantile},
             {"margin", g.margin},
             {"ridge", g.ridge},
             {"train_rows", g.train_rows},
             {"validation_rows", g.validation_rows}};
  }
  const std::string hash = content_hash_hex(payload);

  Json arch = {{"kind", network_kind_name(a.kind)}, {"input_size", a.input_size}, {"output_size", a.output_size}};
  if (a.kind == NetworkKind::kFcn) {
    arch["hidden"] = a.hidden;
  } else {
    arch["width"] = a.width;
    arch["blocks"] = a.blocks;
  }
  Json h = {{"format", kFormatName},           {"format_version", version}, {"architecture", std::move(arch)},
            {"inputs", model.inputs},          {"outputs", model.outputs},  {"tensors", std::move(tensors)},
            {"payload_bytes", payload.size()}, {"payload_fnv1a64", hash}};
  if (model.guard) h["guard"] = std::move(guard);
  // The provenance goes in as the last member, verbatim: it round-trips byte for byte.
  std::string header = json_text(h, JsonLayout::kCompact);
  header.pop_back();
  header.append(",\"provenance\":").append(provenance).append("}");

  std::string file(kMagic, sizeof kMagic);
  append_le_u32(file, version);
  append_le_u32(file, static_cast<std::uint32_t>(header.size()));
  file += header;
  file += payload;
  write_file_atomically(path, file, where);
  model.payload_hash = hash;
}

}  // namespace needlesteer::nn
