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
#include "itkMath.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTensorMassStiffness.h"
#include "itkTetrahedronGeometry.h"
#include "itkVentricularFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

namespace
{
using itk::TetrahedronGeometry;
using SourceType = itk::LeftVentricleModelSource;

itk::BiomechanicalModel::Pointer
Generate(SourceType * source)
{
  source->Update();
  return source->GetOutput();
}

double
MeshVolume(const itk::BiomechanicalModel * model)
{
  const auto p = itk::TetrahedralMeshTopology::GetPositions(model);
  double     v = 0.0;
  for (const auto & t : model->GetTetrahedra())
  {
    v += TetrahedronGeometry::SignedVolume(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
  }
  return v;
}

double
CavityVolume(const itk::BiomechanicalModel * model)
{
  return itk::VentricularFunction::CavityVolume(model, itk::TetrahedralMeshTopology(model));
}
// Valid (CheckTetrahedra, and every signed volume positive, computed here) and conforming: the faces used by one
// tetrahedron only form one closed surface (every edge of it in exactly two of them, Euler characteristic 2);
// faces split differently from their two sides would add closed pieces inside.
void
ExpectValidAndConforming(const itk::BiomechanicalModel * model)
{
  EXPECT_NO_THROW(model->CheckTetrahedra());
  const auto p = itk::TetrahedralMeshTopology::GetPositions(model);
  for (const auto & t : model->GetTetrahedra())
  {
    EXPECT_GT(TetrahedronGeometry::SignedVolume(p[t[0]], p[t[1]], p[t[2]], p[t[3]]), 0.0);
  }
  const itk::TetrahedralMeshTopology                                 topology(model);
  std::map<std::pair<itk::IdentifierType, itk::IdentifierType>, int> edgeUse;
  for (const auto & tri : topology.GetBoundaryTriangles())
  {
    for (unsigned int e = 0; e < 3; ++e)
    {
      const auto a = tri[e], b = tri[(e + 1) % 3];
      ++edgeUse[{ std::min(a, b), std::max(a, b) }];
    }
  }
  for (const auto & e : edgeUse)
  {
    EXPECT_EQ(e.second, 2);
  }
  const long euler = static_cast<long>(topology.GetSurfaceVertices().size()) - static_cast<long>(edgeUse.size()) +
                     static_cast<long>(topology.GetBoundaryTriangles().size());
  EXPECT_EQ(euler, 2);
}
} // namespace

TEST(LeftVentricleModelSource, DefaultModelHasThePapersSizeAndValidTetrahedra)
{
  // Both subdivisions: the reflected one has the same cells, split into the same number of tetrahedra.
  for (const auto subdivision : { SourceType::SubdivisionType::Kuhn, SourceType::SubdivisionType::Reflected })
  {
    SCOPED_TRACE(subdivision);
    auto source = SourceType::New();
    source->SetSubdivision(subdivision);
    auto model = Generate(source);
    EXPECT_EQ(model->GetNumberOfPoints(), 2308u);
    EXPECT_EQ(model->GetNumberOfCells(), 10152u);
    ExpectValidAndConforming(model);
    const auto p = itk::TetrahedralMeshTopology::GetPositions(model);
    double     minAngle = 180.0, minRatio = 1.0;
    for (const auto & t : model->GetTetrahedra())
    {
      minAngle = std::min(minAngle, TetrahedronGeometry::MinimumDihedralAngle(p[t[0]], p[t[1]], p[t[2]], p[t[3]]));
      minRatio = std::min(minRatio, TetrahedronGeometry::RadiusRatio(p[t[0]], p[t[1]], p[t[2]], p[t[3]]));
    }
    // Stated in the class documentation.
    std::cout << "smallest dihedral angle " << minAngle << " deg, smallest radius ratio " << minRatio << std::endl;
    EXPECT_GT(minAngle, 9.5);
    EXPECT_GT(minRatio, 0.3);
  }
}

TEST(LeftVentricleModelSource, ReflectedSubdivisionIsMirrorSymmetricAndDoesNotTwist)
{
  // The mirror y -> -y (the plane phi = 0 through the axis, a sector boundary) maps every tetrahedron of the
  // reflected mesh onto one of its tetrahedra, and none of the Kuhn mesh's. Under a radial push of the endocardium
  // (2 mm inwards, its tangential motion held), the free epicardium of the reflected mesh does not turn about the
  // axis; the chiral Kuhn mesh's does (the static solution of the tensor-mass stiffness, isotropic E = 1, nu = 0.3).
  double twist[2] = { 0.0, 0.0 };
  for (const auto subdivision : { SourceType::SubdivisionType::Kuhn, SourceType::SubdivisionType::Reflected })
  {
    SCOPED_TRACE(subdivision);
    const bool reflected = subdivision == SourceType::SubdivisionType::Reflected;
    auto       source = SourceType::New();
    source->SetSubdivision(subdivision);
    auto       model = Generate(source);
    const auto X = itk::TetrahedralMeshTopology::GetPositions(model);
    // Vertices by position, rounded to 1e-6 mm (the grid's nodes are millimetres apart).
    std::map<std::array<long long, 3>, itk::IdentifierType> byPosition;
    const auto                                              key = [](const itk::Point<double, 3> & p, double ySign) {
      return std::array<long long, 3>{
        { std::llround(p[0] * 1e6), std::llround(ySign * p[1] * 1e6), std::llround(p[2] * 1e6) }
      };
    };
    for (itk::IdentifierType v = 0; v < X.size(); ++v)
    {
      byPosition[key(X[v], 1.0)] = v;
    }
    ASSERT_EQ(byPosition.size(), X.size());
    std::set<std::array<itk::IdentifierType, 4>> tets;
    for (auto t : model->GetTetrahedra())
    {
      std::array<itk::IdentifierType, 4> sorted{ { t[0], t[1], t[2], t[3] } };
      std::sort(sorted.begin(), sorted.end());
      tets.insert(sorted);
    }
    std::size_t mirrored = 0;
    for (const auto & t : tets)
    {
      std::array<itk::IdentifierType, 4> image;
      for (unsigned int k = 0; k < 4; ++k)
      {
        const auto found = byPosition.find(key(X[t[k]], -1.0));
        ASSERT_NE(found, byPosition.end()) << "vertex " << t[k] << " has no mirror image";
        image[k] = found->second;
      }
      std::sort(image.begin(), image.end());
      mirrored += tets.count(image);
    }
    if (reflected)
    {
      EXPECT_EQ(mirrored, tets.size());
    }
    else
    {
      EXPECT_LT(mirrored, tets.size() / 10);
    }
    // The radial push: endocardial vertices (not the basal rim, not the apex node on the axis) prescribed.
    const itk::TetrahedralMeshTopology topology(model);
    using Stiffness = itk::TensorMassStiffness;
    const auto K = Stiffness::Assemble(
      topology,
      X,
      std::vector<Stiffness::Vector3>(model->GetNumberOfCells(), Stiffness::Vector3::Zero()),
      std::vector<Stiffness::Material>(model->GetNumberOfCells(), Stiffness::Material::Isotropic(1.0, 0.3)));
    std::vector<char>               fixed(3 * X.size(), 0);
    std::vector<Stiffness::Vector3> u(X.size(), Stiffness::Vector3::Zero()), f(X.size(), Stiffness::Vector3::Zero());
    const int                       endo = static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV);
    const int                       epi = static_cast<int>(itk::SurfaceTagFlag::Epicardium);
    const int                       base = static_cast<int>(itk::SurfaceTagFlag::Base);
    for (itk::IdentifierType v = 0; v < X.size(); ++v)
    {
      const int tag = model->GetSurfaceTag(v);
      if ((tag & endo) && !(tag & base))
      {
        const double rho = std::hypot(X[v][0], X[v][1]);
        if (rho > 1e-9)
        {
          u[v] = Stiffness::Vector3(-X[v][0], -X[v][1], 0.0) * (2.0 / rho);
        }
        fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = 1;
      }
    }
    Stiffness::SolveStatic(topology, K, f, fixed, u);
    double turn = 0.0;
    int    count = 0;
    for (itk::IdentifierType v = 0; v < X.size(); ++v)
    {
      const int    tag = model->GetSurfaceTag(v);
      const double rho = std::hypot(X[v][0], X[v][1]);
      if ((tag & epi) && !(tag & base) && rho > 1e-9)
      {
        turn += (-X[v][1] * u[v][0] + X[v][0] * u[v][1]) / (rho * rho); // circumferential displacement / radius
        ++count;
      }
    }
    twist[reflected] = turn / count * 180.0 / itk::Math::pi;
    std::cout << subdivision << ": " << mirrored << " of " << tets.size()
              << " tetrahedra mirrored; mean epicardial turn under the radial push " << twist[reflected] << " deg"
              << std::endl;
  }
  EXPECT_LT(std::abs(twist[1]), 1e-9);
  EXPECT_GT(std::abs(twist[0]), 0.05); // -0.1 degrees: the coupling the reflection removes
  // An odd number of sectors puts two unmirrored sectors side by side at the seam: still conforming and positive.
  auto odd = SourceType::New();
  odd->SetSubdivision(SourceType::SubdivisionType::Reflected);
  odd->SetNumberOfCircumferentialSectors(23);
  auto model = Generate(odd);
  EXPECT_EQ(model->GetNumberOfCells(), 10152u / 24 * 23);
  ExpectValidAndConforming(model);
}

TEST(LeftVentricleModelSource, VolumesConvergeToTheAnalyticShellAndCavity)
{
  auto source = SourceType::New();
  EXPECT_NEAR(source->GetAnalyticCavityVolume(), 117286.1, 0.1);
  double previousWall = 1.0, previousCavity = 1.0;
  for (unsigned int scale : { 1u, 2u })
  {
    source->SetNumberOfLongitudinalLayers(24 * scale);
    source->SetNumberOfCircumferentialSectors(24 * scale);
    source->SetNumberOfTransmuralLayers(3 * scale);
    auto         model = Generate(source);
    const double wall = std::abs(MeshVolume(model) / source->GetAnalyticMyocardiumVolume() - 1.0);
    const double cavity = std::abs(CavityVolume(model) / source->GetAnalyticCavityVolume() - 1.0);
    // Inscribed polyhedra: second-order error, 1.3 % for both at the default size, 0.33 % at twice the resolution.
    EXPECT_LT(wall, 0.02) << "scale " << scale;
    EXPECT_LT(cavity, 0.02) << "scale " << scale;
    EXPECT_LT(wall, previousWall / 3.0) << "scale " << scale;
    EXPECT_LT(cavity, previousCavity / 3.0) << "scale " << scale;
    previousWall = scale == 1 ? wall : previousWall;
    previousCavity = scale == 1 ? cavity : previousCavity;
    std::cout << "resolution x" << scale << ": wall volume error " << 100 * wall << " %, cavity " << 100 * cavity
              << " %" << std::endl;
  }
}

TEST(LeftVentricleModelSource, EveryAHASegmentAndLevelIsPresent)
{
  auto               source = SourceType::New();
  auto               model = Generate(source);
  std::map<int, int> count;
  for (itk::IdentifierType c = 0; c < model->GetNumberOfCells(); ++c)
  {
    ++count[model->GetRegionLabel(c)];
  }
  ASSERT_EQ(count.size(), 17u);
  EXPECT_EQ(count.begin()->first, 1);
  EXPECT_EQ(count.rbegin()->first, 17);
  // Segment 1 (basal anterior) is centred on +y, segment 4 (basal inferior) on -y.
  const auto p = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto tets = model->GetTetrahedra();
  for (itk::IdentifierType c = 0; c < tets.size(); ++c)
  {
    const auto & t = tets[c];
    const double y = 0.25 * (p[t[0]][1] + p[t[1]][1] + p[t[2]][1] + p[t[3]][1]);
    if (model->GetRegionLabel(c) == 1)
    {
      EXPECT_GT(y, 0.0);
    }
    if (model->GetRegionLabel(c) == 4)
    {
      EXPECT_LT(y, 0.0);
    }
  }
  source->SetZoning(SourceType::ZoningType::Levels);
  model = Generate(source);
  std::set<int> levels;
  for (itk::IdentifierType c = 0; c < model->GetNumberOfCells(); ++c)
  {
    levels.insert(model->GetRegionLabel(c));
  }
  EXPECT_EQ(levels, (std::set<int>{ 1, 2, 3, 4 }));
}

TEST(LeftVentricleModelSource, HelixAngleAtEndocardiumAndEpicardium)
{
  auto       source = SourceType::New();
  auto       model = Generate(source);
  const auto p = itk::TetrahedralMeshTopology::GetPositions(model);
  // Independent frame: the mesh's own outward vertex normals and the horizontal circumferential direction.
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         normals = topology.ComputeVertexNormals(p);
  const auto &                       fibres = model->GetPointArray("VertexFibreDirection");
  unsigned int                       checked = 0;
  for (itk::IdentifierType v = 0; v < p.size(); ++v)
  {
    const int    tag = model->GetSurfaceTag(v);
    const double rho = std::hypot(p[v][0], p[v][1]);
    if ((tag & static_cast<int>(itk::SurfaceTagFlag::Base)) || rho < 5.0 || tag == 0)
    {
      continue; // the rim's normals lean towards the base plane; the frame is undefined on the axis
    }
    itk::Vector<double, 3> circ, fibre;
    circ[0] = -p[v][1] / rho;
    circ[1] = p[v][0] / rho;
    circ[2] = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      fibre[d] = fibres(v, d);
    }
    auto along = TetrahedronGeometry::Cross(normals[v], circ);
    along /= along.GetNorm();
    if (along[2] < 0)
    {
      along = -along;
    }
    const double helix = std::atan2(fibre * along, fibre * circ) * 180.0 / M_PI;
    const double expected = (tag & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV)) ? 60.0 : -60.0;
    EXPECT_NEAR(helix, expected, 2.0) << "vertex " << v;
    EXPECT_NEAR(fibre.GetNorm(), 1.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(LeftVentricleModelSource, SurfaceTagsMatchTheBoundary)
{
  auto                               source = SourceType::New();
  auto                               model = Generate(source);
  const itk::TetrahedralMeshTopology topology(model);
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    EXPECT_EQ(topology.IsSurfaceVertex(v), model->GetSurfaceTag(v) != 0) << "vertex " << v;
    if (model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::Base))
    {
      EXPECT_EQ(model->GetPoint(v)[2], source->GetBaseHeight());
    }
  }
}

TEST(LeftVentricleModelSource, BadParametersGiveClearErrors)
{
  auto source = SourceType::New();
  source->SetEpicardialShortRadius(20.0);
  std::string text = dbm_test::ExceptionText([&] { source->Update(); });
  EXPECT_NE(text.find("epicardium 20"), std::string::npos) << text;
  source = SourceType::New();
  source->SetBaseHeight(55.0);
  text = dbm_test::ExceptionText([&] { source->Update(); });
  EXPECT_NE(text.find("z = 55"), std::string::npos) << text;
  source = SourceType::New();
  source->SetNumberOfCircumferentialSectors(2);
  text = dbm_test::ExceptionText([&] { source->Update(); });
  EXPECT_NE(text.find("too coarse"), std::string::npos) << text;
  source = SourceType::New();
  source->SetSubdivision(static_cast<SourceType::SubdivisionType>(7));
  text = dbm_test::ExceptionText([&] { source->Update(); });
  EXPECT_NE(text.find("subdivision 7 is not Kuhn or Reflected"), std::string::npos) << text;
  source = SourceType::New();
  source->SetZoning(static_cast<SourceType::ZoningType>(5));
  text = dbm_test::ExceptionText([&] { source->Update(); });
  EXPECT_NE(text.find("zoning 5 is not AHA17 or Levels"), std::string::npos) << text;
}
