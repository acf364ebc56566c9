// tissue.skin in a study file: defaults (no skin), values with units, errors naming the key.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include "study/study.hpp"
#include "study_test_util.hpp"

namespace needlesteer::study {
namespace {

using test::load_error;
using test::load_text;

TEST(SkinConfig, DefaultIsNoSkinAndValuesParseWithUnits) {
  const Study none = load_text("{}\n");
  EXPECT_EQ(none.variants.at(0).config.tissue.skin.thickness, 0.0);
  const Study s = load_text(
      "tissue:\n  skin: {thickness: 8 mm, gap: 4 mm, cells: 3, clamp: tissue, material: {young_modulus: 25 kPa}}\n");
  const SkinConfig& k = s.variants.at(0).config.tissue.skin;
  EXPECT_DOUBLE_EQ(k.thickness, 0.008);
  EXPECT_DOUBLE_EQ(k.gap, 0.004);
  EXPECT_EQ(k.cells, 3);
  EXPECT_EQ(k.clamp, "tissue");
  EXPECT_DOUBLE_EQ(k.material.young_modulus, 25e3);
  EXPECT_DOUBLE_EQ(k.material.poisson_ratio, 0.3);  // the skin's default, not the tissue's 0.45
}

TEST(SkinConfig, BadValuesNameTheKey) {
  EXPECT_HAS(load_error("tissue: {skin: {thickness: -1 mm}}\n"), "tissue.skin.thickness");
  EXPECT_HAS(load_error("tissue: {skin: {thickness: 5 kPa}}\n"), "tissue.skin.thickness");
  EXPECT_HAS(load_error("tissue: {skin: {gap: 0}}\n"), "tissue.skin.gap");
  EXPECT_HAS(load_error("tissue: {skin: {cells: 0}}\n"), "tissue.skin.cells");
  EXPECT_HAS(load_error("tissue: {skin: {clamp: edges}}\n"), "tissue.skin.clamp");
  EXPECT_HAS(load_error("tissue: {skin: {material: {poisson_ratio: 0.5}}}\n"), "tissue.skin.material.poisson_ratio");
  EXPECT_HAS(load_error("tissue: {skin: {thicknes: 5 mm}}\n"), "did you mean 'thickness'");
}

TEST(SkinConfig, CrossChecksNameBothKeys) {
  EXPECT_HAS(load_error("tissue: {mesh: {source: gmsh, file: a.msh}, skin: {thickness: 5 mm}}\n"),
             "tissue.skin.thickness > 0 needs tissue.mesh.source box");
  EXPECT_HAS(load_error("tissue: {skin: {thickness: 5 mm}}\nstart: {entry_face: \"\"}\n"),
             "tissue.skin.thickness > 0 needs start.entry_face to name a box face");
}

}  // namespace
}  // namespace needlesteer::study
