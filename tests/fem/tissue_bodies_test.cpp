// A TissueModel of several bodies: the merge bookkeeping and each body's own material in the
// system (the physics of two bodies against each alone: fem/verification_tissue_bodies.cpp).
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <algorithm>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "fem/tissue_forces.hpp"
#include "fem/tissue_model.hpp"
#include "fem/tissue_system.hpp"
#include "mesh/box_mesh.hpp"

namespace needlesteer::fem {
namespace {

// nx 1 cm cells along x from x0, 2 x 2 cells of 2 x 2 cm across.
TetMesh box(double x0, int nx) {
  return make_box_mesh(
      {.size = Vec3(0.01 * nx, 0.02, 0.02), .origin = Vec3(x0, 0, 0), .cells_x = nx, .cells_y = 2, .cells_z = 2});
}

TissueMaterial material(double E, double density, double alpha, double beta) {
  return {.young_modulus = E, .density = density, .rayleigh_mass = alpha, .rayleigh_stiffness = beta};
}

std::vector<TissueBody> two_bodies() {
  TetMesh a = box(0.0, 3), b = box(0.05, 1);
  std::vector<int> fa = a.nodes_with_tag("x-"), fb = b.nodes_with_tag("x+");
  std::vector<TissueBody> bodies(2);
  bodies[0] = {std::move(a), material(8e3, 1000, 0.1, 0.1), std::move(fa)};
  bodies[1] = {std::move(b), material(20e3, 500, 0.7, 0.01), std::move(fb)};
  return bodies;
}

TEST(TissueBodies, MergedNodesTetsFacesAndFixedNodesKeepTheirBody) {
  const std::vector<TissueBody> bodies = two_bodies();
  const TissueModel m(bodies);
  ASSERT_EQ(m.num_bodies(), 2);
  const int na = bodies[0].mesh.num_nodes(), ta = bodies[0].mesh.num_tets();
  EXPECT_EQ(m.num_nodes(), na + bodies[1].mesh.num_nodes());
  EXPECT_EQ(m.first_node(1), na);
  EXPECT_EQ(m.first_tet(1), ta);
  EXPECT_EQ(m.first_tet(2), m.num_tets());
  for (int i = 0; i < m.num_nodes(); ++i) EXPECT_EQ(m.body_of_node(i), i < na ? 0 : 1);
  for (int e = 0; e < m.num_tets(); ++e) {
    EXPECT_EQ(m.body_of_tet(e), e < ta ? 0 : 1);
    for (int id : m.mesh().tets[e]) EXPECT_EQ(m.body_of_node(id), m.body_of_tet(e));  // no element couples bodies
  }
  // Tags shared by name: the x- faces of both bodies, each on its own nodes.
  EXPECT_EQ(m.mesh().tag_names, bodies[0].mesh.tag_names);
  const int xm = m.mesh().tag_id("x-");
  int faces[2] = {0, 0};
  for (const BoundaryFace& f : m.mesh().faces)
    if (f.tag == xm) ++faces[m.body_of_node(f.nodes[0])];
  EXPECT_EQ(faces[0], 8);  // 2 x 2 cells, 2 triangles each
  EXPECT_EQ(faces[1], 8);
  // Fixed nodes: body 0's as they were, body 1's shifted by its node offset.
  EXPECT_EQ(m.fixed_nodes().size(), bodies[0].fixed_nodes.size() + bodies[1].fixed_nodes.size());
  for (int id : bodies[1].fixed_nodes) EXPECT_TRUE(m.is_fixed(id + na));
  for (int id : bodies[0].fixed_nodes) EXPECT_TRUE(m.is_fixed(id));
  // Each body's mass from its own density.
  double mass[2] = {0, 0};
  for (int i = 0; i < m.num_nodes(); ++i) mass[m.body_of_node(i)] += m.lumped_mass()[i];
  EXPECT_NEAR(mass[0], 1000 * bodies[0].mesh.total_volume(), 1e-12);
  EXPECT_NEAR(mass[1], 500 * bodies[1].mesh.total_volume(), 1e-12);
  EXPECT_EQ(m.material(1).young_modulus, 20e3);
}

TEST(TissueBodies, OneBodyListEqualsTheSingleBodyConstructor) {
  const std::vector<TissueBody> bodies = two_bodies();
  const TissueModel one(bodies[0].mesh, bodies[0].material, bodies[0].fixed_nodes);
  const TissueModel list(std::vector<TissueBody>{bodies[0]});
  EXPECT_EQ(one.rest_positions(), list.rest_positions());
  EXPECT_EQ(one.lumped_mass(), list.lumped_mass());
  EXPECT_EQ(one.fixed_nodes(), list.fixed_nodes());
  for (int e = 0; e < one.num_tets(); ++e) EXPECT_EQ(one.elements()[e].K0, list.elements()[e].K0);
}

TEST(TissueBodies, SystemMatrixUsesEachBodysRayleighTerms) {
  // A = M_b (1 + h alpha_b) + h (h + beta_b) K_b, against M and K assembled independently.
  auto m = std::make_shared<const TissueModel>(two_bodies());
  const double h = 0.02;
  TissueSolverOptions o;
  o.refactor_every = 1;
  TissueSystem sys(m, o, h);
  TissueState s = TissueState::at_rest(*m);
  sys.assemble(s, Vec3(0, -9.81, 0));
  SparseMatrix K = m->full_pattern().make_matrix();
  assemble_stiffness(*m, s.rotations, K);
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(m->num_dofs(), -1.0, 2.0), Aw_free(m->num_free_dofs()),
                  w_free(m->num_free_dofs());
  for (int i : m->fixed_nodes()) w.segment<3>(3 * i).setZero();
  m->gather_free(w, w_free);
  Aw_free = sys.system_matrix() * w_free;
  const Eigen::VectorXd Kw = K * w;
  Eigen::VectorXd expected(m->num_dofs());
  for (int i = 0; i < m->num_nodes(); ++i) {
    const TissueMaterial& mat = m->material(m->body_of_node(i));
    expected.segment<3>(3 * i) = (1 + h * mat.rayleigh_mass) * m->lumped_mass()[i] * w.segment<3>(3 * i) +
                                 h * (h + mat.rayleigh_stiffness) * Kw.segment<3>(3 * i);
  }
  Eigen::VectorXd expected_free(m->num_free_dofs());
  m->gather_free(expected, expected_free);
  EXPECT_LT((Aw_free - expected_free).norm(), 1e-12 * expected_free.norm());
}

TEST(TissueBodies, BadInputNamesTheBody) {
  std::vector<TissueBody> bodies = two_bodies();
  bodies[1].material.young_modulus = -1;
  try {
    TissueModel m(bodies);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("body 1"), std::string::npos) << e.what();
  }
  bodies = two_bodies();
  bodies[1].fixed_nodes.push_back(bodies[1].mesh.num_nodes());  // out of its own mesh
  EXPECT_THROW(TissueModel{bodies}, InputError);
  EXPECT_THROW(TissueModel{std::vector<TissueBody>{}}, InputError);
}

}  // namespace
}  // namespace needlesteer::fem
