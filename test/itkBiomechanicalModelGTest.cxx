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
#include "itkBiomechanicalModel.h"
#include "itkLeftVentricleModelSource.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTriangleCell.h"
#include "itkTetrahedronGeometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using dbm_test::PointType;
using itk::TetrahedronGeometry;

namespace
{
PointType
P(double x, double y, double z)
{
  PointType p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}
} // namespace

TEST(TetrahedronGeometry, VolumeAndOrientation)
{
  EXPECT_DOUBLE_EQ(TetrahedronGeometry::SignedVolume(P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0, 0, 1)), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(TetrahedronGeometry::SignedVolume(P(0, 0, 0), P(0, 1, 0), P(1, 0, 0), P(0, 0, 1)), -1.0 / 6.0);
  EXPECT_DOUBLE_EQ(TetrahedronGeometry::SignedVolume(P(0, 0, 0), P(2, 0, 0), P(0, 3, 0), P(0, 0, 4)), 4.0);
}

TEST(TetrahedronGeometry, BarycentricGradientsAreTheShapeFunctionGradients)
{
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial)
  {
    std::array<PointType, 4> p;
    for (auto & q : p)
    {
      q = P(u(rng), u(rng), u(rng));
    }
    if (TetrahedronGeometry::SignedVolume(p[0], p[1], p[2], p[3]) < 0)
    {
      std::swap(p[1], p[2]);
    }
    std::array<itk::Vector<double, 3>, 4> g;
    const double                          v = TetrahedronGeometry::BarycentricGradients(p[0], p[1], p[2], p[3], g);
    EXPECT_NEAR(v, TetrahedronGeometry::SignedVolume(p[0], p[1], p[2], p[3]), 1e-15);
    // lambda_j is linear with lambda_j(p_k) = delta_jk, so g_j . (p_k - p_0) = delta_jk - delta_j0.
    for (unsigned int j = 0; j < 4; ++j)
    {
      for (unsigned int k = 1; k < 4; ++k)
      {
        const double expected = (j == k ? 1.0 : 0.0) - (j == 0 ? 1.0 : 0.0);
        EXPECT_NEAR(g[j] * (p[k] - p[0]), expected, 1e-9);
      }
    }
    // Barycentric coordinates of a random convex combination are its weights.
    const double w[4] = { 0.1, 0.2, 0.3, 0.4 };
    PointType    x = P(0, 0, 0);
    for (unsigned int k = 0; k < 4; ++k)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        x[d] += w[k] * p[k][d];
      }
    }
    const auto l = TetrahedronGeometry::BarycentricCoordinates(x, p[0], p[1], p[2], p[3]);
    for (unsigned int k = 0; k < 4; ++k)
    {
      EXPECT_NEAR(l[k], w[k], 1e-9);
    }
  }
}

TEST(TetrahedronGeometry, QualityOfTheRegularTetrahedron)
{
  const PointType a = P(1, 1, 1), b = P(1, -1, -1), c = P(-1, 1, -1), d = P(-1, -1, 1);
  EXPECT_NEAR(TetrahedronGeometry::RadiusRatio(a, b, c, d), 1.0, 1e-12);
  EXPECT_NEAR(TetrahedronGeometry::MinimumDihedralAngle(a, b, c, d), std::acos(1.0 / 3.0) * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(std::abs(TetrahedronGeometry::RelativeVolume(a, b, c, d)), 1.0 / std::sqrt(2.0), 1e-12);
  // The corner tetrahedron: dihedral angles 90 (three) and acos(1/sqrt(3)) = 54.7356 (three).
  EXPECT_NEAR(TetrahedronGeometry::MinimumDihedralAngle(P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0, 0, 1)),
              std::acos(1.0 / std::sqrt(3.0)) * 180.0 / M_PI,
              1e-9);
}

TEST(TetrahedralMeshTopology, CubeBoundarySurfaceHasOutwardTriangles)
{
  auto                               cube = dbm_test::MakeCube();
  const itk::TetrahedralMeshTopology topology(cube);
  const auto                         positions = itk::TetrahedralMeshTopology::GetPositions(cube);
  ASSERT_EQ(topology.GetBoundaryTriangles().size(), 12u); // two per cube face
  // 12 cube edges + 6 face diagonals + the body diagonal.
  EXPECT_EQ(topology.GetEdges().size(), 19u);
  EXPECT_EQ(topology.GetSurfaceVertices().size(), 8u);
  double    area = 0.0;
  PointType centre = P(0.5, 0.5, 0.5);
  for (const auto & tri : topology.GetBoundaryTriangles())
  {
    const auto n =
      TetrahedronGeometry::Cross(positions[tri[1]] - positions[tri[0]], positions[tri[2]] - positions[tri[0]]);
    area += 0.5 * n.GetNorm();
    // The normal is an axis direction pointing away from the cube's centre.
    const auto unit = n / n.GetNorm();
    EXPECT_NEAR(std::abs(unit[0]) + std::abs(unit[1]) + std::abs(unit[2]), 1.0, 1e-12);
    EXPECT_GT(unit * (positions[tri[0]] - centre), 0.0);
  }
  EXPECT_NEAR(area, 6.0, 1e-12);
  const auto normals = topology.ComputeVertexNormals(positions);
  for (unsigned int v = 0; v < 8; ++v)
  {
    EXPECT_NEAR(normals[v].GetNorm(), 1.0, 1e-12);
    EXPECT_GT(normals[v] * (positions[v] - centre), 0.0);
  }
  // Corners 0 and 7 lie on the diagonal of all three of their faces, so each face weighs the same.
  for (unsigned int d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(normals[0][d], -1.0 / std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(normals[7][d], 1.0 / std::sqrt(3.0), 1e-12);
  }
  const auto range = topology.GetVertexTetrahedra(0);
  EXPECT_EQ(range.second - range.first, 6);
  const auto range1 = topology.GetVertexTetrahedra(1);
  EXPECT_EQ(range1.second - range1.first, 2); // tetrahedra (0,1,3,7) and (0,5,1,7)
}

TEST(TetrahedralMeshTopology, TwoCubesShareAnInteriorFace)
{
  // Two cubes side by side along x share the face x = 1: its 2 triangles are interior.
  auto                   a = dbm_test::MakeCube();
  std::vector<PointType> points = itk::TetrahedralMeshTopology::GetPositions(a);
  auto                   tets = a->GetTetrahedra();
  // Second cube: vertex i maps to the first cube's vertex with x+1; reuse the shared x = 1 vertices.
  std::array<itk::IdentifierType, 8> map;
  for (unsigned int i = 0; i < 8; ++i)
  {
    if ((i & 1) == 0)
    {
      map[i] = i + 1; // x = 1 vertices of the first cube
    }
    else
    {
      map[i] = points.size();
      points.push_back(P(2.0, (i >> 1) & 1, (i >> 2) & 1));
    }
  }
  const auto first = a->GetTetrahedra();
  for (const auto & t : first)
  {
    tets.push_back({ map[t[0]], map[t[1]], map[t[2]], map[t[3]] });
  }
  auto model = dbm_test::ModelType::New();
  model->SetGeometry(points, tets);
  ASSERT_NO_THROW(model->CheckTetrahedra());
  const itk::TetrahedralMeshTopology topology(model);
  EXPECT_EQ(topology.GetBoundaryTriangles().size(), 20u);
  EXPECT_EQ(topology.GetSurfaceVertices().size(), 12u);
}

TEST(TetrahedralMeshTopology, WallCrossingsAgainstTheSlabAndABruteForceSearch)
{
  // A slab 6 mm thick (z from -3 to 3): from the inner vertices of the lower face the ray along -n = +z leaves at
  // the upper face, 6 mm away, straight above.
  auto                               slab = dbm_test::Slab();
  const itk::TetrahedralMeshTopology slabTopology(slab);
  const auto                         positions = itk::TetrahedralMeshTopology::GetPositions(slab);
  const auto                         normals = slabTopology.ComputeVertexNormals(positions);
  std::vector<itk::IdentifierType>   lower;
  for (const auto v : slabTopology.GetSurfaceVertices())
  {
    if (positions[v][2] < -2.9 && std::abs(positions[v][0]) < 14.0 && std::abs(positions[v][1]) < 14.0)
    {
      lower.push_back(v);
    }
  }
  ASSERT_EQ(lower.size(), 25u);
  const auto crossings = slabTopology.ComputeWallCrossings(lower, positions, normals, 10.0);
  for (size_t i = 0; i < lower.size(); ++i)
  {
    ASSERT_TRUE(crossings[i].Found) << "vertex " << lower[i];
    EXPECT_NEAR(crossings[i].Point(positions).EuclideanDistanceTo(positions[lower[i]]), 6.0, 1e-9);
    auto above = positions[lower[i]];
    above[2] = 3.0;
    EXPECT_NEAR(crossings[i].Point(positions).EuclideanDistanceTo(above), 0.0, 1e-9);
  }
  // Beyond reach: not found.
  for (const auto & c : slabTopology.ComputeWallCrossings(lower, positions, normals, 5.9))
  {
    EXPECT_FALSE(c.Found);
  }
  // The generic model (curved, two surfaces and a base): the binned search against every boundary triangle.
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  const auto *                       model = source->GetOutput();
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         x = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                         n = topology.ComputeVertexNormals(x);
  const auto &                       vertices = topology.GetSurfaceVertices();
  const double                       reach = 20.0;
  const auto                         binned = topology.ComputeWallCrossings(vertices, x, n, reach);
  unsigned int                       found = 0;
  for (size_t i = 0; i < vertices.size(); ++i)
  {
    const auto v = vertices[i];
    double     nearest = reach;
    bool       hit = false;
    for (const auto & tri : topology.GetBoundaryTriangles())
    {
      if (tri[0] == v || tri[1] == v || tri[2] == v)
        continue;
      // The crossing of the ray x + t d with the triangle's plane, then inside-ness from the signed areas.
      const auto   d = -n[v];
      const auto   e = TetrahedronGeometry::Cross(x[tri[1]] - x[tri[0]], x[tri[2]] - x[tri[0]]);
      const double along = e * d;
      if (std::abs(along) < 1e-12)
        continue;
      const double t = (e * (x[tri[0]] - x[v])) / along;
      if (!(t > 0.0) || t >= nearest)
        continue;
      const auto q = x[v] + d * t;
      bool       inside = true;
      for (unsigned int k = 0; k < 3; ++k)
        inside = inside && TetrahedronGeometry::Cross(x[tri[(k + 1) % 3]] - x[tri[k]], q - x[tri[k]]) * e >=
                             -1e-6 * e.GetSquaredNorm();
      if (inside)
      {
        nearest = t;
        hit = true;
      }
    }
    ASSERT_EQ(binned[i].Found, hit) << "vertex " << v;
    if (hit)
    {
      EXPECT_NEAR(binned[i].Point(x).EuclideanDistanceTo(x[v]), nearest, 1e-9) << "vertex " << v;
      ++found;
    }
  }
  std::cout << found << " of " << vertices.size() << " surface vertices cross the wall within " << reach << " mm"
            << std::endl;
  EXPECT_GT(found, vertices.size() / 2);
  // Bad input is named.
  EXPECT_NE(dbm_test::ExceptionText([&] {
              topology.ComputeWallCrossings(vertices, positions, n, reach);
            }).find("positions and"),
            std::string::npos);
  EXPECT_NE(
    dbm_test::ExceptionText([&] { topology.ComputeWallCrossings(vertices, x, n, -1.0); }).find("-1 mm, must be finite"),
    std::string::npos);
  auto bad = x;
  bad[vertices[7]][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(dbm_test::ExceptionText([&] {
              topology.ComputeWallCrossings(vertices, bad, n, reach);
            }).find("surface vertex " + std::to_string(vertices[7]) + " is not finite"),
            std::string::npos);
  EXPECT_NE(dbm_test::ExceptionText([&] {
              topology.ComputeWallCrossings({ x.size() }, x, n, reach);
            }).find("is beyond the mesh's"),
            std::string::npos);
}

TEST(BiomechanicalModel, CheckTetrahedraNamesTheBadTetrahedron)
{
  auto cube = dbm_test::MakeCube();
  EXPECT_NO_THROW(cube->CheckTetrahedra());

  auto inverted = dbm_test::MakeCube();
  auto tets = inverted->GetTetrahedra();
  std::swap(tets[4][1], tets[4][2]);
  inverted->SetGeometry(itk::TetrahedralMeshTopology::GetPositions(inverted), tets);
  const std::string invertedText = dbm_test::ExceptionText([&] { inverted->CheckTetrahedra(); });
  EXPECT_NE(invertedText.find("tetrahedron 4"), std::string::npos) << invertedText;
  EXPECT_NE(invertedText.find("inverted"), std::string::npos) << invertedText;
  EXPECT_NE(invertedText.find("-0.16666"), std::string::npos) << invertedText;

  auto flat = dbm_test::ModelType::New();
  flat->SetGeometry({ P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(1, 1, 0) }, { { 0, 1, 2, 3 } });
  const std::string flatText = dbm_test::ExceptionText([&] { flat->CheckTetrahedra(); });
  EXPECT_NE(flatText.find("degenerate"), std::string::npos) << flatText;

  auto nan = dbm_test::MakeCube();
  nan->SetPoint(5, P(std::nan(""), 0, 0));
  const std::string nanText = dbm_test::ExceptionText([&] { nan->CheckTetrahedra(); });
  EXPECT_NE(nanText.find("vertex 5"), std::string::npos) << nanText;
  EXPECT_NE(nanText.find("non-finite"), std::string::npos) << nanText;

  auto missing = dbm_test::ModelType::New();
  missing->SetGeometry({ P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0, 0, 1) }, { { 0, 1, 2, 9 } });
  const std::string missingText = dbm_test::ExceptionText([&] { missing->CheckTetrahedra(); });
  EXPECT_NE(missingText.find("vertex 9"), std::string::npos) << missingText;
}

TEST(BiomechanicalModel, NamedArraysTravelThroughGraftAndDeepCopy)
{
  auto cube = dbm_test::MakeCube();
  cube->InitializeStandardAttributes();
  cube->SetRegionLabel(2, 5);
  itk::Vector<double, 3> fibre;
  fibre[0] = 0.6;
  fibre[1] = 0.8;
  fibre[2] = 0.0;
  cube->SetFibreDirection(1, fibre);
  cube->SetSurfaceTag(7,
                      static_cast<int>(itk::SurfaceTagFlag::Epicardium) | static_cast<int>(itk::SurfaceTagFlag::Base));
  auto & strain = cube->AddCellArray("Strain", 9, itk::ModelDataArray::ValueKind::Real, 0.25);
  strain(3, 4) = -1.5;

  auto grafted = dbm_test::ModelType::New();
  grafted->Graft(cube);
  EXPECT_EQ(grafted->GetRegionLabel(2), 5);
  EXPECT_EQ(grafted->GetFibreDirection(1), fibre);
  EXPECT_EQ(grafted->GetSurfaceTag(7), 12);
  EXPECT_EQ(grafted->GetCellArray("Strain")(3, 4), -1.5);
  EXPECT_EQ(grafted->GetNumberOfCells(), 6u);

  auto copy = dbm_test::ModelType::New();
  copy->DeepCopy(cube);
  cube->SetPoint(0, P(9, 9, 9));
  EXPECT_EQ(copy->GetPoint(0), P(0, 0, 0));
  EXPECT_EQ(copy->GetCellArray("Strain"), cube->GetCellArray("Strain"));

  EXPECT_NE(dbm_test::ExceptionText([&] { cube->GetCellArray("NoSuchArray"); }).find("NoSuchArray"), std::string::npos);
  itk::ModelDataArray wrong;
  wrong.Name = "Wrong";
  wrong.NumberOfComponents = 1;
  wrong.Values.assign(5, 0.0);
  EXPECT_NE(dbm_test::ExceptionText([&] { cube->SetCellArray(wrong); }).find("6 tetrahedra"), std::string::npos);
  cube->GetCellArray("Strain").Values.pop_back();
  EXPECT_NE(dbm_test::ExceptionText([&] { cube->CheckArrays(); }).find("Strain"), std::string::npos);
}

TEST(BiomechanicalModel, NonTetrahedralCellIsRejected)
{
  auto model = dbm_test::MakeCube();
  using TriangleType = itk::TriangleCell<dbm_test::ModelType::CellType>;
  dbm_test::ModelType::CellAutoPointer cell;
  auto *                               tri = new TriangleType;
  tri->SetPointId(0, 0);
  tri->SetPointId(1, 1);
  tri->SetPointId(2, 2);
  cell.TakeOwnership(tri);
  model->SetCell(6, cell);
  const std::string text = dbm_test::ExceptionText([&] { model->GetTetrahedra(); });
  EXPECT_NE(text.find("cell 6 is not a tetrahedron"), std::string::npos) << text;
}

// A plain itk::Mesh reaching a stage's model input is named, not read past as a model.
TEST(BiomechanicalModel, FromInputNamesAPlainMesh)
{
  EXPECT_EQ(itk::BiomechanicalModel::FromInput(nullptr, "input"), nullptr);
  const auto cube = dbm_test::MakeCube();
  EXPECT_EQ(itk::BiomechanicalModel::FromInput(cube.GetPointer(), "input"), cube.GetPointer());
  auto         mesh = itk::Mesh<double, 3>::New();
  const auto   text = dbm_test::ExceptionText([&] { itk::BiomechanicalModel::FromInput(mesh, "deformed model"); });
  const char * expected = "the deformed model is an itk::Mesh, not an itk::BiomechanicalModel";
  EXPECT_NE(text.find(expected), std::string::npos) << text;
}
