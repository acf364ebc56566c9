// The .nsmodel format (schema/model_format.md): bit-exact round trips, the byte layout a Python
// reader relies on, and every kind of bad file refused with its path and its problem.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/hash.hpp"  // fnv1a64: checked against the published vectors in tests/io
#include "io/json.hpp"
#include "nn/model_file.hpp"
#include "nn_test_models.hpp"

namespace needlesteer::nn {
namespace {

using testing::fcn;
using ::testing::HasSubstr;
using testing::random_model;
using testing::rfcn;
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::uint32_t u32_at(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

struct Parts {
  std::string header, payload;
};

Parts split(const std::string& file) {
  const std::uint32_t h = u32_at(file, 12);
  return {file.substr(16, h), file.substr(16 + h)};
}

// Replaces `from` by `to` in the header (which must contain it) and fixes header_bytes: the
// payload and its hash stay valid, so the reader meets exactly the edited field.
void edit_header(const fs::path& p, const std::string& from, const std::string& to) {
  std::string file = read_all(p);
  Parts parts = split(file);
  const auto at = parts.header.find(from);
  ASSERT_NE(at, std::string::npos) << "the header has no " << from << ":\n" << parts.header;
  parts.header.replace(at, from.size(), to);
  const auto h = static_cast<std::uint32_t>(parts.header.size());
  file.replace(12, 4, reinterpret_cast<const char*>(&h), 4);
  write_all(p, file.substr(0, 16) + parts.header + parts.payload);
}

void expect_refused(const fs::path& p, const std::string& problem) {
  try {
    read_model_file(p);
    ADD_FAILURE() << "read " << p << " without complaint; expected: " << problem;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), p.string());
    EXPECT_THAT(e.what(), HasSubstr(p.string()));
    EXPECT_THAT(e.what(), HasSubstr(problem));
  }
}

void expect_same(const ModelFile& a, const ModelFile& b) {
  EXPECT_EQ(a.arch.kind, b.arch.kind);
  EXPECT_EQ(a.arch.input_size, b.arch.input_size);
  EXPECT_EQ(a.arch.output_size, b.arch.output_size);
  if (a.arch.kind == NetworkKind::kFcn) {
    EXPECT_EQ(a.arch.hidden, b.arch.hidden);
  } else {
    EXPECT_EQ(a.arch.width, b.arch.width);
    EXPECT_EQ(a.arch.blocks, b.arch.blocks);
  }
  EXPECT_EQ(a.inputs, b.inputs);
  EXPECT_EQ(a.outputs, b.outputs);
  auto bits_equal = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
  };
  EXPECT_TRUE(bits_equal(a.input_scaler.mean, b.input_scaler.mean));
  EXPECT_TRUE(bits_equal(a.input_scaler.scale, b.input_scaler.scale));
  EXPECT_TRUE(bits_equal(a.output_scaler.mean, b.output_scaler.mean));
  EXPECT_TRUE(bits_equal(a.output_scaler.scale, b.output_scaler.scale));
  ASSERT_EQ(a.weights.size(), b.weights.size());
  for (const auto& [name, w] : a.weights) {
    ASSERT_TRUE(b.weights.count(name)) << name;
    const auto& v = b.weights.at(name);
    ASSERT_EQ(w.rows(), v.rows()) << name;
    ASSERT_EQ(w.cols(), v.cols()) << name;
    EXPECT_EQ(std::memcmp(w.data(), v.data(), sizeof(float) * w.size()), 0) << name;
  }
  EXPECT_EQ(a.provenance_json, b.provenance_json);
}

class NnModelFile : public testing::ScratchDir {
 protected:
  // A small valid file (fcn 14-8-8-6) to damage.
  fs::path good_file() {
    ModelFile m = random_model(fcn({8, 8}), 7);
    const fs::path p = dir_ / "good.nsmodel";
    write_model_file(p, m);
    return p;
  }
};

// ---- round trips -----------------------------------------------------------------------------

// A guard of n inputs and 3 clusters with lower-triangular whitenings (values, not a calibration).
InputGuard some_guard(int n, std::uint64_t seed) {
  Rng r(seed);
  InputGuard g;
  g.means = Eigen::MatrixXd::NullaryExpr(3, n, [&] { return r.normal(); });
  g.whitening = Eigen::MatrixXd::Zero(3 * n, n);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) g.whitening(k * n + i, j) = r.normal() + (i == j ? 3.0 : 0.0);
  g.threshold = 7.25;
  g.train_rows = 1000;
  g.validation_rows = 100;
  return g;
}

TEST_F(NnModelFile, AGuardIsWrittenAsFormatVersion2AndReadBackBitExact) {
  ModelFile m = random_model(fcn({8, 8}), 11, InputLayout::kNeedleFrameRef);
  const fs::path plain = dir_ / "plain.nsmodel", guarded = dir_ / "guarded.nsmodel";
  write_model_file(plain, m);
  EXPECT_EQ(u32_at(read_all(plain), 8), 1u);  // no guard: every program reads it
  EXPECT_FALSE(read_model_file(plain).guard.has_value());
  m.guard = some_guard(24, 3);
  write_model_file(guarded, m);
  EXPECT_EQ(u32_at(read_all(guarded), 8), 2u);
  const ModelFile back = read_model_file(guarded);
  expect_same(m, back);
  ASSERT_TRUE(back.guard.has_value());
  EXPECT_EQ(back.guard->means, m.guard->means);
  EXPECT_EQ(back.guard->whitening, m.guard->whitening);
  EXPECT_EQ(back.guard->threshold, 7.25);
  EXPECT_EQ(back.guard->validation_rows, 100);
  EXPECT_NE(back.payload_hash, read_model_file(plain).payload_hash);  // the guard is in the payload
}

TEST_F(NnModelFile, RefusesAGuardOfAnotherSizeThanTheNetwork) {
  ModelFile m = random_model(fcn({8, 8}), 12);
  m.guard = some_guard(13, 4);
  try {
    write_model_file(dir_ / "bad.nsmodel", m);
    ADD_FAILURE() << "wrote a guard of 13 inputs for a network of 14";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the guard is for 13 inputs"));
  }
  m.guard = some_guard(14, 4);
  const fs::path p = dir_ / "g.nsmodel";
  write_model_file(p, m);
  edit_header(p, R"("shape":[42,14])", R"("shape":[39,13])");
  expect_refused(p, "tensor guard_whitening has shape [39, 13], expected [42, 14]");
}

TEST_F(NnModelFile, RefusesAGuardInAVersion1FileAndAVersion2FileWithoutOne) {
  ModelFile m = random_model(fcn({8, 8}), 13);
  m.guard = some_guard(14, 5);
  const fs::path p = dir_ / "g.nsmodel";
  write_model_file(p, m);
  edit_header(p, R"("format_version":2)", R"("format_version":1)");
  std::string b = read_all(p);
  b[8] = 1;
  write_all(p, b);
  expect_refused(p, "a guard in a format version 1 file");
  const fs::path q = good_file();
  edit_header(q, R"("format_version":1)", R"("format_version":2)");
  b = read_all(q);
  b[8] = 2;
  write_all(q, b);
  expect_refused(q, "format version 2 without a guard");
}

TEST_F(NnModelFile, SmallFcnRoundTripIsBitExact) {
  ModelFile m = random_model(fcn({8, 8}), 1);
  const fs::path p = dir_ / "fcn.nsmodel";
  write_model_file(p, m);
  EXPECT_EQ(m.payload_hash.size(), 16u);
  const ModelFile back = read_model_file(p);
  expect_same(m, back);
  EXPECT_EQ(back.payload_hash, m.payload_hash);
}

TEST_F(NnModelFile, RfcnRoundTripIsBitExact) {
  ModelFile m = random_model(rfcn(16, 3), 2);
  const fs::path p = dir_ / "rfcn.nsmodel";
  write_model_file(p, m);
  const ModelFile back = read_model_file(p);
  expect_same(m, back);
  EXPECT_TRUE(back.arch.hidden.empty());  // fcn's field, meaningless for an rfcn
}

TEST_F(NnModelFile, NeedleFrameRoundTripKeepsItsLayout) {
  for (const Architecture& a : {fcn({8, 8}), rfcn(8, 2)}) {
    ModelFile m = random_model(a, 12, InputLayout::kNeedleFrame);
    const fs::path p = dir_ / "needle.nsmodel";
    write_model_file(p, m);
    const ModelFile back = read_model_file(p);
    expect_same(m, back);
    EXPECT_EQ(back.arch.input_size, 21);
    EXPECT_EQ(model_layout(back), InputLayout::kNeedleFrame);
    EXPECT_EQ(back.weights.at(a.kind == NetworkKind::kFcn ? "hidden.0.weight" : "inp.weight").cols(), 21);
  }
  EXPECT_EQ(model_layout(random_model(fcn({4}), 1)), InputLayout::kPaper);
}

TEST_F(NnModelFile, FullSizeFcnRoundTripIsBitExact) {
  ModelFile m = random_model(fcn({512, 512, 512}), 3);
  const fs::path p = dir_ / "fcn512.nsmodel";
  write_model_file(p, m);
  const ModelFile back = read_model_file(p);
  expect_same(m, back);
  // 536070 float32 weights and 40 float64 scalers, a little padding, a header of a few KB.
  EXPECT_GT(fs::file_size(p), 536070u * 4 + 40 * 8);
  EXPECT_LT(fs::file_size(p), 536070u * 4 + 40 * 8 + 8192);
}

TEST_F(NnModelFile, WritingTwiceGivesTheSameBytesAndOverwrites) {
  ModelFile m = random_model(fcn({8, 8}), 4);
  const fs::path p = dir_ / "m.nsmodel";
  write_model_file(p, m);
  const std::string first = read_all(p);
  write_model_file(p, m);
  EXPECT_EQ(read_all(p), first);
  m.weights.at("out.bias")(0, 0) += 1.0f;
  write_model_file(p, m);
  EXPECT_NE(read_all(p), first);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // no temporaries left
}

TEST_F(NnModelFile, WriteCreatesTheDirectory) {
  ModelFile m = random_model(fcn({8}), 5);
  const fs::path p = dir_ / "models" / "deep" / "m.nsmodel";
  write_model_file(p, m);
  expect_same(m, read_model_file(p));
}

// ---- the byte layout (what load_nsmodel in schema/model_format.md reads) ---------------------

TEST_F(NnModelFile, LayoutFollowsTheSchema) {
  ModelFile m = random_model(rfcn(16, 2), 6);
  const fs::path p = dir_ / "m.nsmodel";
  write_model_file(p, m);
  const std::string file = read_all(p);
  ASSERT_GE(file.size(), 16u);
  EXPECT_EQ(file.substr(0, 8), std::string("NSMODEL\0", 8));
  EXPECT_EQ(u32_at(file, 8), 1u);
  const Parts parts = split(file);
  const Json h = Json::parse(parts.header);  // as Python's json.loads would read it
  EXPECT_EQ(h["format"], "needlesteer-model");
  EXPECT_EQ(h["format_version"], 1);
  EXPECT_EQ(h["architecture"]["kind"], "rfcn");
  EXPECT_EQ(h["architecture"]["width"], 16);
  EXPECT_EQ(h["architecture"]["blocks"], 2);
  EXPECT_EQ(h["inputs"].get<std::vector<std::string>>(), default_input_names());
  EXPECT_EQ(h["outputs"].get<std::vector<std::string>>(), default_output_names());
  EXPECT_EQ(h["payload_bytes"].get<std::size_t>(), parts.payload.size());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(parts.payload)));
  EXPECT_EQ(h["payload_fnv1a64"], hex);
  EXPECT_EQ(m.payload_hash, hex);
  EXPECT_EQ(h["provenance"]["training"]["epochs"], 200);

  // Every tensor, read the way numpy's frombuffer does, is the one written; weights come first
  // in state_dict order, as the schema's example shows.
  const auto expected = expected_tensors(m.arch);
  ASSERT_EQ(h["tensors"].size(), expected.size() + 4);
  EXPECT_EQ(h["tensors"][0]["name"], "inp.weight");
  EXPECT_EQ(h["tensors"][0]["offset"], 0);
  for (const auto& t : h["tensors"]) {
    const auto name = t["name"].get<std::string>();
    const auto shape = t["shape"].get<std::vector<int>>();
    const auto offset = t["offset"].get<std::size_t>();
    std::size_t n = 1;
    for (const int d : shape) n *= static_cast<std::size_t>(d);
    if (name.starts_with("input_") || name.starts_with("output_")) {
      EXPECT_EQ(t["dtype"], "float64") << name;
      const StandardScaler& s = name.starts_with("input_") ? m.input_scaler : m.output_scaler;
      const Eigen::VectorXd& v = name.ends_with("_mean") ? s.mean : s.scale;
      ASSERT_EQ(n, static_cast<std::size_t>(v.size())) << name;
      EXPECT_EQ(parts.payload.compare(offset, 8 * n, reinterpret_cast<const char*>(v.data()), 8 * n), 0) << name;
    } else {
      EXPECT_EQ(t["dtype"], "float32") << name;
      const auto& w = m.weights.at(name);
      ASSERT_EQ(n, static_cast<std::size_t>(w.size())) << name;
      EXPECT_EQ(shape[0], w.rows()) << name;
      EXPECT_EQ(parts.payload.compare(offset, 4 * n, reinterpret_cast<const char*>(w.data()), 4 * n), 0) << name;
    }
  }
}

TEST(NnExpectedTensors, FollowPyTorchStateDictNames) {
  const auto f = expected_tensors(fcn({32, 16}));
  const std::vector<std::pair<std::string, std::vector<int>>> want_f{
      {"hidden.0.weight", {32, 14}}, {"hidden.0.bias", {32}}, {"hidden.1.weight", {16, 32}},
      {"hidden.1.bias", {16}},       {"out.weight", {6, 16}}, {"out.bias", {6}}};
  EXPECT_EQ(f, want_f);
  const auto r = expected_tensors(rfcn(8, 1));
  const std::vector<std::pair<std::string, std::vector<int>>> want_r{
      {"inp.weight", {8, 14}},         {"inp.bias", {8}},
      {"blocks.0.fc1.weight", {8, 8}}, {"blocks.0.fc1.bias", {8}},
      {"blocks.0.fc2.weight", {8, 8}}, {"blocks.0.fc2.bias", {8}},
      {"out.weight", {6, 8}},          {"out.bias", {6}}};
  EXPECT_EQ(r, want_r);
}

TEST(NnDefaultNames, MatchTheSampleTableOrder) {
  ASSERT_EQ(default_input_names().size(), static_cast<std::size_t>(kModelInputs));
  ASSERT_EQ(default_output_names().size(), static_cast<std::size_t>(kModelOutputs));
  EXPECT_EQ(default_input_names().front(), "x");
  EXPECT_EQ(default_input_names()[9], "theta1");
  EXPECT_EQ(default_input_names().back(), "rcm_z");
  EXPECT_EQ(default_output_names().back(), "drz");
}

// ---- bad files -------------------------------------------------------------------------------

TEST_F(NnModelFile, GoodFileReads) { EXPECT_NO_THROW(read_model_file(good_file())); }

TEST_F(NnModelFile, RefusesAMissingFile) {
  expect_refused(dir_ / "nope.nsmodel", "cannot read the model file: No such file or directory");
}

TEST_F(NnModelFile, RefusesADirectory) { expect_refused(dir_, "cannot read the model file: is a directory"); }

// A study naming a device as its model (found by the input fuzzer: /dev/zero was read until
// memory ran out) is refused at once.
TEST_F(NnModelFile, RefusesADevice) { expect_refused("/dev/zero", "not a regular file"); }

TEST_F(NnModelFile, RefusesAFileTruncatedByOneByte) {
  const fs::path p = good_file();
  const std::string b = read_all(p);
  write_all(p, b.substr(0, b.size() - 1));
  expect_refused(p,
                 "truncated: " + std::to_string(b.size() - 1) + " bytes, the header says " + std::to_string(b.size()));
}

TEST_F(NnModelFile, RefusesAFileTruncatedInsideTheHeader) {
  const fs::path p = good_file();
  write_all(p, read_all(p).substr(0, 40));
  expect_refused(p, "truncated: 40 bytes");
  write_all(p, std::string("NSMODEL\0\1\0", 10));
  expect_refused(p, "truncated: 10 bytes");
}

// An empty file has no bytes to compare with the magic (and no data pointer: UBSan caught a
// memcmp on it); a one-byte file either starts the magic or does not.
TEST_F(NnModelFile, RefusesAnEmptyAndAOneByteFile) {
  const fs::path p = dir_ / "short.nsmodel";
  write_all(p, "");
  expect_refused(p, "truncated: 0 bytes, shorter than the 16-byte preamble");
  write_all(p, "N");
  expect_refused(p, "truncated: 1 bytes, shorter than the 16-byte preamble");
  write_all(p, "x");
  expect_refused(p, "not a needlesteer model file (magic 78, expected 4E 53 4D 4F 44 45 4C 00)");
}

TEST_F(NnModelFile, RefusesATrailingByte) {
  const fs::path p = good_file();
  const std::string b = read_all(p);
  write_all(p, b + '\0');
  expect_refused(
      p, "trailing bytes: " + std::to_string(b.size() + 1) + " bytes, the header says " + std::to_string(b.size()));
}

TEST_F(NnModelFile, RefusesAPng) {
  const fs::path p = dir_ / "image.nsmodel";
  write_all(p, std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16) + std::string(100, '\0'));
  expect_refused(p, "not a needlesteer model file (magic 89 50 4E 47 0D 0A 1A 0A");
}

TEST_F(NnModelFile, RefusesATextFile) {
  const fs::path p = dir_ / "notes.txt";
  write_all(p, "model: fcn\n");
  expect_refused(p, "not a needlesteer model file");
  write_all(p, "ns");  // shorter than the magic, and not its start either
  expect_refused(p, "not a needlesteer model file");
}

TEST_F(NnModelFile, RefusesANewerFormatVersion) {
  const fs::path p = good_file();
  std::string b = read_all(p);
  b[8] = 3;
  write_all(p, b);
  expect_refused(p, "format version 3 is newer than this program reads (2)");
}

TEST_F(NnModelFile, RefusesAFlippedPayloadByte) {
  const fs::path p = good_file();
  std::string b = read_all(p);
  b[b.size() - 100] ^= 0x01;
  write_all(p, b);
  expect_refused(p, "payload hash mismatch");
}

TEST_F(NnModelFile, RefusesAHeaderThatIsNotJson) {
  const fs::path p = good_file();
  edit_header(p, "\"format\":", "format:");  // YAML would take it; JSON does not
  expect_refused(p, "the header is not a JSON object");
}

TEST_F(NnModelFile, RefusesAHeaderWithANameTwice) {
  const fs::path p = good_file();
  edit_header(p, "\"format_version\":1,", "\"format_version\":1,\"format_version\":1,");
  expect_refused(p, "the header is not a JSON object: at byte");
  expect_refused(p, "the name \"format_version\" is given twice in one object");
}

TEST_F(NnModelFile, RefusesAHeaderThatIsAnArray) {
  const fs::path p = good_file();
  std::string file = read_all(p);
  const std::string header = "[1]";
  const auto h = static_cast<std::uint32_t>(header.size());
  file.replace(12, 4, reinterpret_cast<const char*>(&h), 4);
  write_all(p, file.substr(0, 16) + header);
  expect_refused(p, "the header is not a JSON object");
}

TEST_F(NnModelFile, RefusesAnIntegerTooLarge) {
  const fs::path p = good_file();
  edit_header(p, "\"payload_bytes\":", "\"payload_bytes\":18446744073709551615,\"x\":");
  expect_refused(p, "header field payload_bytes is too large");
}

TEST_F(NnModelFile, RefusesAFractionalSize) {
  const fs::path p = good_file();
  edit_header(p, "\"input_size\":14", "\"input_size\":14.0");
  expect_refused(p, "header field architecture.input_size is not an integer");
}

TEST_F(NnModelFile, RefusesAnotherFormatName) {
  const fs::path p = good_file();
  edit_header(p, "\"needlesteer-model\"", "\"needlesteer-study\"");
  expect_refused(p, "header format \"needlesteer-study\" is not needlesteer-model");
}

TEST_F(NnModelFile, RefusesArchitectureCnn) {
  const fs::path p = good_file();
  edit_header(p, "\"kind\":\"fcn\"", "\"kind\":\"cnn\"");
  expect_refused(p, "architecture kind \"cnn\" is not fcn or rfcn");
}

TEST_F(NnModelFile, RefusesInputSize13) {
  const fs::path p = good_file();
  edit_header(p, "\"input_size\":14", "\"input_size\":13");
  expect_refused(p,
                 "input size 13, expected 14 (layout paper), 21 (layout needle-frame) or 24 (layout needle-frame-ref)");
}

TEST_F(NnModelFile, RefusesOutputSize7) {
  const fs::path p = good_file();
  edit_header(p, "\"output_size\":6", "\"output_size\":7");
  expect_refused(p, "output size 7, expected 6");
}

TEST_F(NnModelFile, RefusesAQuotedNumber) {
  const fs::path p = good_file();
  edit_header(p, "\"input_size\":14", "\"input_size\":\"14\"");
  expect_refused(p, "header field architecture.input_size is not an integer");
}

TEST_F(NnModelFile, RefusesAMissingTensor) {
  const fs::path p = good_file();
  edit_header(p, "\"hidden.1.bias\"", "\"hidden.1.bais\"");
  expect_refused(p, "missing tensor hidden.1.bias");
}

TEST_F(NnModelFile, RefusesAnUnexpectedTensor) {
  const fs::path p = good_file();
  edit_header(p, "{\"name\":\"out.bias\"",
              "{\"name\":\"extra\",\"dtype\":\"float32\",\"shape\":[1],\"offset\":0},{\"name\":\"out.bias\"");
  expect_refused(p, "unexpected tensor extra");
}

TEST_F(NnModelFile, RefusesATensorOfTheWrongShape) {
  const fs::path p = good_file();
  edit_header(p, "\"name\":\"hidden.1.weight\",\"dtype\":\"float32\",\"shape\":[8,8]",
              "\"name\":\"hidden.1.weight\",\"dtype\":\"float32\",\"shape\":[8,4]");
  expect_refused(p, "tensor hidden.1.weight has shape [8, 4], expected [8, 8]");
}

TEST_F(NnModelFile, RefusesAnArchitectureThatDisagreesWithTheTensors) {
  const fs::path p = good_file();
  edit_header(p, "\"hidden\":[8,8]", "\"hidden\":[8,4]");
  expect_refused(p, "tensor hidden.1.weight has shape [8, 8], expected [4, 8]");
}

TEST_F(NnModelFile, RefusesATensorOfTheWrongDtype) {
  const fs::path p = good_file();
  edit_header(p, "\"name\":\"out.weight\",\"dtype\":\"float32\"", "\"name\":\"out.weight\",\"dtype\":\"float64\"");
  expect_refused(p, "tensor out.weight has dtype float64, expected float32");
}

TEST_F(NnModelFile, RefusesATensorPastThePayload) {
  const fs::path p = good_file();
  edit_header(p, "\"name\":\"hidden.0.weight\",\"dtype\":\"float32\",\"shape\":[8,14],\"offset\":0",
              "\"name\":\"hidden.0.weight\",\"dtype\":\"float32\",\"shape\":[8,14],\"offset\":100000");
  expect_refused(p, "tensor hidden.0.weight has offset 100000, outside the");
}

TEST_F(NnModelFile, RefusesAProvenanceThatIsNotAnObject) {
  const fs::path p = good_file();
  const std::string file = read_all(p);
  const std::string header = split(file).header;
  const auto at = header.find("\"provenance\":");
  ASSERT_NE(at, std::string::npos);
  edit_header(p, header.substr(at), "\"provenance\":[1]}");
  expect_refused(p, "header field provenance is not an object");
}

// ---- refused writes --------------------------------------------------------------------------

void expect_write_refused(const fs::path& p, ModelFile m, const std::string& problem) {
  try {
    write_model_file(p, m);
    ADD_FAILURE() << "wrote " << p << " without complaint; expected: " << problem;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), p.string());
    EXPECT_THAT(e.what(), HasSubstr(problem));
  }
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(NnModelFile, WriteRefusesBadModels) {
  const fs::path p = dir_ / "bad.nsmodel";
  const ModelFile good = random_model(fcn({8, 8}), 9);

  ModelFile m = good;
  m.weights.at("hidden.1.weight") = Weights::mapped_type::Zero(8, 4);
  expect_write_refused(p, m, "tensor hidden.1.weight has shape [8, 4], expected [8, 8]");
  m = good;
  m.weights.at("out.bias") = Weights::mapped_type::Zero(1, 6);
  expect_write_refused(p, m, "tensor out.bias has shape [1, 6], expected [6]");
  m = good;
  m.weights.erase("hidden.0.bias");
  expect_write_refused(p, m, "missing tensor hidden.0.bias");
  m = good;
  m.weights.emplace("hidden.2.weight", Weights::mapped_type::Zero(8, 8));
  expect_write_refused(p, m, "unexpected tensor hidden.2.weight");
  m = good;
  m.weights.at("out.weight")(1, 2) = std::numeric_limits<float>::quiet_NaN();
  expect_write_refused(p, m, "tensor out.weight holds a value that is not finite");
  m = good;
  m.arch.input_size = 13;
  expect_write_refused(
      p, m, "input size 13, expected 14 (layout paper), 21 (layout needle-frame) or 24 (layout needle-frame-ref)");
  m = good;
  m.inputs.pop_back();
  expect_write_refused(p, m, "inputs has 13 names, expected 14");
  m = good;
  m.output_scaler.scale[2] = 0.0;
  expect_write_refused(p, m, "output_scaler scale[2] is 0");
  m = good;
  m.provenance_json = "{commands: [1]}";  // YAML, not JSON
  expect_write_refused(p, m, "provenance_json is not a JSON object");
  m = good;
  m.provenance_json = "[1, 2]";
  expect_write_refused(p, m, "provenance_json is not a JSON object");
  m = good;
  m.provenance_json = "{\"a\": 1} {}";
  expect_write_refused(p, m, "provenance_json is not a JSON object");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 0);  // no temporaries
}

TEST_F(NnModelFile, ProvenanceIsKeptVerbatimWithoutSurroundingSpace) {
  ModelFile m = random_model(fcn({8}), 10);
  m.provenance_json = "\n  {\"a\" :\t[ 1, 2.50 ],\n \"b\": {}}  \n";
  const fs::path p = dir_ / "m.nsmodel";
  write_model_file(p, m);
  EXPECT_EQ(read_model_file(p).provenance_json, "{\"a\" :\t[ 1, 2.50 ],\n \"b\": {}}");
}

// ---- the shipped models ----------------------------------------------------------------------

// Every model in models/ (written before the header moved to nlohmann/json) still loads, and
// writing what was read gives the file back byte for byte: the format's bytes did not move.
TEST_F(NnModelFile, ShippedModelsReadAndRewriteByteForByte) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(NEEDLESTEER_SOURCE_DIR) / "models")) {
    if (e.path().extension() != ".nsmodel") continue;
    ++n;
    ModelFile m = read_model_file(e.path());
    const fs::path copy = dir_ / e.path().filename();
    write_model_file(copy, m);
    const std::string original = read_all(e.path()), rewritten = read_all(copy);
    EXPECT_EQ(rewritten.size(), original.size()) << e.path();
    EXPECT_TRUE(rewritten == original) << e.path() << "\n" << split(rewritten).header;
    EXPECT_EQ(split(rewritten).header, split(original).header) << e.path();
  }
  EXPECT_GE(n, 3);
}

// The header of a small fixed model, byte for byte as the format (and every file written so far)
// spells it: compact JSON, members in this order, the provenance verbatim at the end.
TEST_F(NnModelFile, HeaderBytesAreTheFormats) {
  ModelFile m = random_model(fcn({2}), 14);
  m.provenance_json = "{\"k\": [1, 2.5]}";
  const fs::path p = dir_ / "tiny.nsmodel";
  write_model_file(p, m);
  const std::string header = split(read_all(p)).header;
  const std::string want =
      R"({"format":"needlesteer-model","format_version":1,"architecture":{"kind":"fcn","input_size":14,)"
      R"("output_size":6,"hidden":[2]},"inputs":["x","y","z","rx","ry","rz","e_x","e_y","e_z","theta1",)"
      R"("theta2","rcm_x","rcm_y","rcm_z"],"outputs":["dx","dy","dz","drx","dry","drz"],"tensors":[)"
      R"({"name":"hidden.0.weight","dtype":"float32","shape":[2,14],"offset":0},)"
      R"({"name":"hidden.0.bias","dtype":"float32","shape":[2],"offset":112},)"
      R"({"name":"out.weight","dtype":"float32","shape":[6,2],"offset":120},)"
      R"({"name":"out.bias","dtype":"float32","shape":[6],"offset":168},)"
      R"({"name":"input_mean","dtype":"float64","shape":[14],"offset":192},)"
      R"({"name":"input_scale","dtype":"float64","shape":[14],"offset":304},)"
      R"({"name":"output_mean","dtype":"float64","shape":[6],"offset":416},)"
      R"({"name":"output_scale","dtype":"float64","shape":[6],"offset":464}],"payload_bytes":512,)"
      R"("payload_fnv1a64":")" +
      m.payload_hash + R"(","provenance":{"k": [1, 2.5]}})";
  EXPECT_EQ(header, want);
}

// ---- scaler ----------------------------------------------------------------------------------

TEST(NnStandardScaler, FitMatchesAHandComputation) {
  Eigen::MatrixXd data(4, 2);
  data << 1.0, 0.1,  //
      2.0, 0.1,      //
      4.0, 0.1,      //
      7.0, 0.1;
  const StandardScaler s = StandardScaler::fit(data);
  ASSERT_EQ(s.mean.size(), 2);
  ASSERT_EQ(s.scale.size(), 2);
  EXPECT_DOUBLE_EQ(s.mean[0], 3.5);
  EXPECT_DOUBLE_EQ(s.mean[1], 0.1);
  // Population std (ddof 0): deviations -2.5 -1.5 0.5 3.5, squares sum to 21, / 4.
  EXPECT_DOUBLE_EQ(s.scale[0], std::sqrt(21.0 / 4.0));
  EXPECT_EQ(s.scale[1], 1.0);  // a constant column (0.1 is inexact: the variance is only ~0)

  const Eigen::Vector2d x(5.0, 0.3);
  const Eigen::VectorXd z = s.transform(x);
  EXPECT_DOUBLE_EQ(z[0], 1.5 / std::sqrt(5.25));
  EXPECT_DOUBLE_EQ(z[1], 0.3 - s.mean[1]);
  EXPECT_LT((s.inverse(z) - x).norm(), 1e-15);
}

TEST(NnStandardScaler, ZeroColumnGetsScaleOne) {
  const StandardScaler s = StandardScaler::fit(Eigen::MatrixXd::Zero(3, 1));
  EXPECT_EQ(s.mean[0], 0.0);
  EXPECT_EQ(s.scale[0], 1.0);
}

TEST(NnStandardScaler, FitOnNoRowsIsRefused) { EXPECT_THROW(StandardScaler::fit(Eigen::MatrixXd(0, 3)), InputError); }

TEST_F(NnModelFile, RefusesNamesThatAreNoLayout) {
  // The paper's input names with the needle frame's outputs; 21 inputs with the paper's names.
  ModelFile m = random_model(fcn({8}), 13);
  m.outputs = layout_output_names(InputLayout::kNeedleFrame);
  expect_write_refused(dir_ / "mixed.nsmodel", m, "are not a layout this program knows (paper: [x, y, z");
  const fs::path p = good_file();
  edit_header(p, "\"theta1\"", "\"theta_1\"");
  expect_refused(p, "inputs [x, y, z, rx, ry, rz, e_x, e_y, e_z, theta_1,");
}

}  // namespace
}  // namespace needlesteer::nn
