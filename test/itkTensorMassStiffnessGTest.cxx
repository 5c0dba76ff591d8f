/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#include "dbmTestHelpers.h"
#include "itkLeftVentricleModelSource.h"
#include "itkTensorMassStiffness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using K = itk::TensorMassStiffness;
using Vector3 = K::Vector3;
using Matrix3 = K::Matrix3;

K::Material
Transverse()
{
  K::Material m;
  m.Lambda = 2.0;
  m.MuTransverse = 0.7;
  m.MuLongitudinal = 1.3;
  m.Alpha = 0.4;
  m.Beta = 0.9;
  return m;
}

// The law sigma(e) of the class documentation, written directly.
Matrix3
Stress(const Matrix3 & e, const Vector3 & a, const K::Material & m)
{
  const Matrix3 A = a * a.transpose();
  const double  aea = a.dot(e * a);
  return m.Lambda * e.trace() * Matrix3::Identity() + 2 * m.MuTransverse * e +
         m.Alpha * (aea * Matrix3::Identity() + e.trace() * A) +
         2 * (m.MuLongitudinal - m.MuTransverse) * (A * e + e * A) + m.Beta * aea * A;
}

struct Mesh
{
  itk::BiomechanicalModel::Pointer   model;
  itk::TetrahedralMeshTopology       topology;
  std::vector<itk::Point<double, 3>> rest;
};

Mesh
MakeMesh(itk::BiomechanicalModel::Pointer model)
{
  Mesh m{ model, itk::TetrahedralMeshTopology(model), itk::TetrahedralMeshTopology::GetPositions(model) };
  return m;
}
} // namespace

TEST(TensorMassStiffness, BlocksAreSymmetricBalancedAndMatchTheConstitutiveLaw)
{
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    std::array<itk::Point<double, 3>, 4> p;
    for (auto & q : p)
      for (unsigned int d = 0; d < 3; ++d)
        q[d] = u(rng);
    std::array<itk::Vector<double, 3>, 4> gi;
    const double volume = std::abs(itk::TetrahedronGeometry::BarycentricGradients(p[0], p[1], p[2], p[3], gi));
    std::array<Vector3, 4> g;
    for (unsigned int k = 0; k < 4; ++k)
      g[k] = Vector3(gi[k][0], gi[k][1], gi[k][2]);
    const Vector3     a = Vector3(u(rng), u(rng), u(rng)).normalized();
    const K::Material m = Transverse();
    for (unsigned int j = 0; j < 4; ++j)
    {
      Matrix3 row = Matrix3::Zero();
      for (unsigned int k = 0; k < 4; ++k)
      {
        const Matrix3 Kjk = K::Block(g, volume, a, m, j, k);
        row += Kjk;
        EXPECT_LT((Kjk - K::Block(g, volume, a, m, k, j).transpose()).norm(), 1e-12 * (1 + Kjk.norm()));
        // Independent: the bilinear form V e(u_j):sigma(e(u_k)) for unit displacements of vertices j and k.
        for (unsigned int pp = 0; pp < 3; ++pp)
          for (unsigned int q = 0; q < 3; ++q)
          {
            const Matrix3 gradJ = Vector3::Unit(pp) * g[j].transpose();
            const Matrix3 gradK = Vector3::Unit(q) * g[k].transpose();
            const Matrix3 ej = 0.5 * (gradJ + gradJ.transpose());
            const Matrix3 ek = 0.5 * (gradK + gradK.transpose());
            const double  energy = volume * (ej.cwiseProduct(Stress(ek, a, m))).sum();
            EXPECT_NEAR(Kjk(pp, q), energy, 1e-10 * (1 + std::abs(energy)));
          }
      }
      EXPECT_LT(row.norm(), 1e-10); // rows of blocks sum to zero
    }
  }
}

TEST(TensorMassStiffness, RigidMotionsGiveNoForce)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  Mesh                 mesh = MakeMesh(source->GetOutput());
  std::vector<Vector3> fibres(mesh.topology.GetTetrahedra().size());
  for (itk::SizeValueType c = 0; c < fibres.size(); ++c)
  {
    const auto f = mesh.model->GetFibreDirection(c);
    fibres[c] = Vector3(f[0], f[1], f[2]);
  }
  const auto K1 = K::Assemble(mesh.topology, mesh.rest, fibres, std::vector<K::Material>(fibres.size(), Transverse()));
  const Vector3        t(0.3, -0.2, 0.5), w(0.01, 0.02, -0.015);
  std::vector<Vector3> u(mesh.rest.size()), f;
  for (itk::SizeValueType v = 0; v < u.size(); ++v)
  {
    const Vector3 x(mesh.rest[v][0], mesh.rest[v][1], mesh.rest[v][2]);
    u[v] = t + w.cross(x); // translation and infinitesimal rotation
  }
  K::Force(mesh.topology, K1, u, f);
  double worst = 0.0, scale = 0.0;
  for (const auto & v : K1.Vertex)
    scale = std::max(scale, v.norm());
  for (const auto & x : f)
    worst = std::max(worst, x.norm());
  EXPECT_LT(worst, 1e-9 * scale);
}

TEST(TensorMassStiffness, UniaxialStretchAlongAndAcrossTheFibre)
{
  // A 3 x 3 x 3 block of cubes, [0, 30]^3, fibre along x or y, stretched u = eps x e_x: the reaction on the
  // face x = 30 is -sigma_xx * area, with sigma_xx = (lambda + 2 muT + 2 alpha + 4 (muL - muT) + beta) eps
  // along the fibre and (lambda + 2 muT) eps across it (uniaxial strain).
  auto              model = dbm_test::CubeBlock(3, 10.0, false);
  Mesh              mesh = MakeMesh(model);
  const K::Material m = Transverse();
  const double      eps = 1e-3;
  for (const int across : { 0, 1 })
  {
    std::vector<Vector3> fibres(mesh.topology.GetTetrahedra().size(), across ? Vector3::UnitY() : Vector3::UnitX());
    const auto assembled = K::Assemble(mesh.topology, mesh.rest, fibres, std::vector<K::Material>(fibres.size(), m));
    std::vector<Vector3> u(mesh.rest.size()), f;
    for (itk::SizeValueType v = 0; v < u.size(); ++v)
      u[v] = Vector3(eps * mesh.rest[v][0], 0, 0);
    K::Force(mesh.topology, assembled, u, f);
    double reaction = 0.0, interior = 0.0;
    for (itk::SizeValueType v = 0; v < u.size(); ++v)
    {
      if (std::abs(mesh.rest[v][0] - 30.0) < 1e-9)
        reaction += f[v][0];
      if (!mesh.topology.IsSurfaceVertex(v))
        interior = std::max(interior, f[v].norm());
    }
    const double modulus =
      across ? m.Lambda + 2 * m.MuTransverse
             : m.Lambda + 2 * m.MuTransverse + 2 * m.Alpha + 4 * (m.MuLongitudinal - m.MuTransverse) + m.Beta;
    EXPECT_NEAR(reaction, -modulus * eps * 900.0, 1e-9 * modulus * eps * 900.0) << (across ? "across" : "along");
    EXPECT_LT(interior, 1e-12) << "a linear field is in equilibrium inside";
  }
}

TEST(TensorMassStiffness, PatchTestReproducesALinearFieldInside)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->SetNumberOfTransmuralLayers(4);
  source->Update();
  // A homogeneous (transversely isotropic, one fibre direction) material: then a linear field is the exact
  // equilibrium, which linear tetrahedra must reproduce.
  Mesh                       mesh = MakeMesh(source->GetOutput());
  const std::vector<Vector3> fibres(mesh.topology.GetTetrahedra().size(), Vector3(1, 2, 3).normalized());
  const auto                 assembled =
    K::Assemble(mesh.topology, mesh.rest, fibres, std::vector<K::Material>(fibres.size(), Transverse()));
  Matrix3 G;
  G << 0.01, -0.02, 0.005, 0.003, 0.015, -0.01, 0.007, 0.002, -0.012;
  const Vector3 c(0.4, -0.1, 0.25);
  const auto    linear = [&](itk::SizeValueType v) {
    return Vector3(G * Vector3(mesh.rest[v][0], mesh.rest[v][1], mesh.rest[v][2]) + c);
  };
  std::vector<Vector3> u(mesh.rest.size(), Vector3::Zero()), f(mesh.rest.size(), Vector3::Zero());
  std::vector<char>    fixed(3 * u.size(), 0);
  unsigned int         interior = 0;
  for (itk::SizeValueType v = 0; v < u.size(); ++v)
  {
    if (mesh.topology.IsSurfaceVertex(v))
    {
      u[v] = linear(v);
      fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = 1;
    }
    else
      ++interior;
  }
  K::SolveStatic(mesh.topology, assembled, f, fixed, u, 1e-14);
  double worst = 0.0;
  for (itk::SizeValueType v = 0; v < u.size(); ++v)
    worst = std::max(worst, (u[v] - linear(v)).norm());
  EXPECT_GT(interior, 1000u);
  EXPECT_LT(worst, 1e-10);
}

TEST(TensorMassStiffness, LameThickWalledSphereUnderInternalPressure)
{
  // Hemispherical shell a = 10, b = 20 (the LV source with equal radii and its base plane at z = 0), symmetry
  // conditions on the planes z = 0, y = 0 and x = 0, pressure p inside: radial displacement
  // u(r) = p a^3 / (E (b^3 - a^3)) [(1 - 2 nu) r + (1 + nu) b^3 / (2 r^2)].
  const double a = 10.0, b = 20.0, E = 1.0, nu = 0.3, p = 0.01;
  double       previous = 1.0;
  // 10 x 20 x 8 cells (9,120 tetrahedra), then twice as fine in every direction.
  for (const unsigned int scale : { 1u, 2u })
  {
    const std::array<unsigned int, 3> resolution{ { 10 * scale, 20 * scale, 8 * scale } };
    auto                              source = itk::LeftVentricleModelSource::New();
    source->SetEndocardialShortRadius(a);
    source->SetEndocardialLongRadius(a);
    source->SetEpicardialShortRadius(b);
    source->SetEpicardialLongRadius(b);
    source->SetBaseHeight(0.0);
    source->SetNumberOfLongitudinalLayers(resolution[0]);
    source->SetNumberOfCircumferentialSectors(resolution[1]);
    source->SetNumberOfTransmuralLayers(resolution[2]);
    source->Update();
    Mesh                       mesh = MakeMesh(source->GetOutput());
    const std::vector<Vector3> fibres(mesh.topology.GetTetrahedra().size(), Vector3::Zero());
    const auto                 assembled = K::Assemble(
      mesh.topology, mesh.rest, fibres, std::vector<K::Material>(fibres.size(), K::Material::Isotropic(E, nu)));
    std::vector<Vector3> u(mesh.rest.size(), Vector3::Zero()), f(mesh.rest.size(), Vector3::Zero());
    std::vector<char>    fixed(3 * u.size(), 0);
    const int            endo = static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV);
    for (const auto & tri : mesh.topology.GetBoundaryTriangles())
    {
      if (!(mesh.model->GetSurfaceTag(tri[0]) & endo) || !(mesh.model->GetSurfaceTag(tri[1]) & endo) ||
          !(mesh.model->GetSurfaceTag(tri[2]) & endo))
        continue;
      Vector3 q[3];
      for (unsigned int k = 0; k < 3; ++k)
        q[k] = Vector3(mesh.rest[tri[k]][0], mesh.rest[tri[k]][1], mesh.rest[tri[k]][2]);
      // Outward normal of the wall (into the cavity) times twice the area; pressure pushes the other way.
      const Vector3 n2 = (q[1] - q[0]).cross(q[2] - q[0]);
      for (unsigned int k = 0; k < 3; ++k)
        f[tri[k]] -= p * n2 / 6.0;
    }
    for (itk::SizeValueType v = 0; v < u.size(); ++v)
    {
      const auto & x = mesh.rest[v];
      fixed[3 * v + 2] = std::abs(x[2]) < 1e-9;
      fixed[3 * v + 1] = std::abs(x[1]) < 1e-9;
      fixed[3 * v + 0] = std::abs(x[0]) < 1e-9;
    }
    K::SolveStatic(mesh.topology, assembled, f, fixed, u, 1e-12);
    double error = 0.0;
    int    count = 0;
    for (itk::SizeValueType v = 0; v < u.size(); ++v)
    {
      const Vector3 x(mesh.rest[v][0], mesh.rest[v][1], mesh.rest[v][2]);
      const double  r = x.norm();
      if (!mesh.topology.IsSurfaceVertex(v) || std::abs(x[2]) < 1e-9)
        continue;
      const double exact =
        p * a * a * a / (E * (b * b * b - a * a * a)) * ((1 - 2 * nu) * r + (1 + nu) * b * b * b / (2 * r * r));
      error += std::abs(u[v].dot(x / r) / exact - 1.0);
      ++count;
    }
    error /= count;
    std::cout << mesh.topology.GetTetrahedra().size() << " tetrahedra: mean relative error of the radial displacement "
              << 100 * error << " %" << std::endl;
    if (scale == 1)
    {
      EXPECT_LT(error, 0.04); // measured 3.5 %: linear tetrahedra on a faceted shell
    }
    else
    {
      EXPECT_LT(error, previous);
    }
    previous = error;
  }
}

// An isotropic material is stable exactly when mu > 0 and the bulk modulus lambda + 2 mu / 3 > 0; the check
// computes the elasticity's eigenvalues from the stress law, so this analytic boundary tests it.
TEST(TensorMassStiffness, InvalidMaterialsAreRefusedWithTheirValues)
{
  using dbm_test::ExceptionText;
  EXPECT_NE(ExceptionText([] { K::Material::Isotropic(-1.0, 0.3); }).find("Young's modulus -1"), std::string::npos);
  EXPECT_NE(ExceptionText([] { K::Material::Isotropic(0.0, 0.3); }).find("Young's modulus 0"), std::string::npos);
  EXPECT_NE(ExceptionText([] { K::Material::Isotropic(1.0, 0.5); }).find("Poisson's ratio 0.5"), std::string::npos);
  EXPECT_NE(ExceptionText([] { K::Material::Isotropic(1.0, -1.0); }).find("Poisson's ratio -1"), std::string::npos);
  EXPECT_NO_THROW(K::CheckMaterial(K::Material::Isotropic(3.0, 0.45), 0));
  EXPECT_NO_THROW(K::CheckMaterial(K::Material::Isotropic(3.0, -0.9), 0));

  K::Material m;
  m.MuTransverse = m.MuLongitudinal = 0.3;
  m.Lambda = -2.0 * 0.3 / 3.0 + 0.01;
  EXPECT_NO_THROW(K::CheckMaterial(m, 7));
  m.Lambda = -2.0 * 0.3 / 3.0 - 0.01;
  const std::string text = ExceptionText([&] { K::CheckMaterial(m, 7); });
  EXPECT_NE(text.find("tetrahedron 7"), std::string::npos) << text;
  EXPECT_NE(text.find("not positive definite"), std::string::npos) << text;

  K::Material fibre = K::Material::Isotropic(1.0, 0.3);
  fibre.MuLongitudinal = -0.1; // shear along the fibre with negative stiffness
  EXPECT_NE(ExceptionText([&] { K::CheckMaterial(fibre, 2); }).find("not positive definite"), std::string::npos);
  fibre.MuLongitudinal = 0.5 * fibre.MuTransverse;
  EXPECT_NO_THROW(K::CheckMaterial(fibre, 2));
  fibre.Scale = 0.0;
  EXPECT_NE(ExceptionText([&] { K::CheckMaterial(fibre, 2); }).find("scale 0"), std::string::npos);
  fibre.Scale = std::nan("");
  EXPECT_NE(ExceptionText([&] { K::CheckMaterial(fibre, 2); }).find("non-finite"), std::string::npos);
}
