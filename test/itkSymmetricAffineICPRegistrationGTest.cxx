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
#include "dbmRegistrationHelpers.h"
#include "dbmTestHelpers.h"
#include "itkBoundaryPointSearch.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkLeftVentricleModelSource.h"
#include "itkMeshToImageRasterizer.h"
#include "itkSymmetricAffineICPRegistration.h"
#include "itkTetrahedralMeshTopology.h"

#include "itkCommand.h"
#include "vnl/vnl_det.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace
{
using namespace dbm_registration;

// An edge of 700 over 0.7 mm (a logistic) at x = 0.
double
Step(double x)
{
  return 1.0 / (1.0 + std::exp(-x / 0.7));
}

// A 60^3 image on a 1 mm grid centred at 0 with the given intensity at each voxel centre (in visiting order); or
// another number of slices, another slice spacing (z), also centred.
template <typename F>
ImageType::Pointer
GridImage(F && intensity, unsigned int slices = 60, double sliceSpacing = 1.0)
{
  auto image = ImageType::New();
  image->SetRegions(itk::Size<3>{ { 60, 60, slices } });
  ImageType::SpacingType spacing;
  spacing.Fill(1.0);
  spacing[2] = sliceSpacing;
  image->SetSpacing(spacing);
  ImageType::PointType origin;
  origin.Fill(-29.5);
  origin[2] = -0.5 * (slices - 1.0) * sliceSpacing;
  image->SetOrigin(origin);
  image->Allocate();
  itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    ImageType::PointType p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(static_cast<float>(intensity(p)));
  }
  return image;
}

// A rising step of 700 at |x|_inf = edge (mm), smooth over 0.7 mm, on a 1 mm grid, with Gaussian noise.
ImageType::Pointer
StepImage(double edge, double noise = 0.0, unsigned int seed = 1)
{
  std::mt19937                     rng(seed);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
  return GridImage([&](const ImageType::PointType & p) {
    const double r = std::max({ std::abs(p[0]), std::abs(p[1]), std::abs(p[2]) });
    return 100.0 + 700.0 * Step(r - edge) + (noise > 0.0 ? gauss(rng) : 0.0);
  });
}

// A cube model of half-width 15 mm (n^3 cells) centred at 0, every vertex tagged epicardium.
ModelType::Pointer
CubeModel(unsigned int n)
{
  auto model = dbm_test::CubeBlock(n, 30.0 / n, false, -15.0);
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    model->SetSurfaceTag(v, static_cast<int>(itk::SurfaceTagFlag::Epicardium));
  }
  return model;
}

// Vertices inside a face (axis-aligned normal), away from edges and corners.
bool
FaceCentre(const ModelType::PointType & p)
{
  int onFace = 0, nearEdge = 0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    onFace += std::abs(std::abs(p[d]) - 15.0) < 1e-9;
    nearEdge += std::abs(std::abs(p[d]) - 15.0) < 5.0;
  }
  return onFace == 1 && nearEdge == 1;
}

// Search criteria for an edge that rises by 700 going outward from a dark (100) side: the region range and the
// gradient threshold well inside what the edge gives.
SearchType::SurfaceParameters
RisingEdge(double extent)
{
  SearchType::SurfaceParameters p;
  p.Extent = extent;
  p.GradientSign = +1;
  p.InsideMinimum = 50;
  p.InsideMaximum = 400;
  p.GradientThreshold = 50;
  return p;
}

// A uniform image (no edges, so no matches) of 40^3 voxels of 3 mm around the generic model.
ImageType::Pointer
FlatImage()
{
  auto flat = ImageType::New();
  flat->SetRegions(itk::Size<3>{ { 40, 40, 40 } });
  ImageType::PointType origin;
  origin.Fill(-60.0);
  flat->SetOrigin(origin);
  ImageType::SpacingType spacing;
  spacing.Fill(3.0);
  flat->SetSpacing(spacing);
  flat->Allocate();
  flat->FillBuffer(100.0f);
  return flat;
}
} // namespace

TEST(BoundaryPointSearch, FindsAKnownStepAlongTheNormals)
{
  // A cube model of half-width 15 mm centred at 0 in an image with a rising step at |x|_inf = 18 mm: on the
  // face centres the normals are axis-aligned and the boundary is 3 mm outward.
  auto                               model = CubeModel(3);
  auto                               image = StepImage(18.0);
  ImageType::PointType               origin = image->GetOrigin();
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         positions = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                         normals = topology.ComputeVertexNormals(positions);
  auto                               search = SearchType::New();
  auto                               target = search->Bind(image, model, topology);
  const auto                         p = RisingEdge(8.0);
  search->SetSurfaceParameters(Surface::Epicardium, p);
  const auto faceCentre = [&](itk::IdentifierType v) {
    int onFace = 0;
    for (unsigned int d = 0; d < 3; ++d)
      onFace += std::abs(std::abs(positions[v][d]) - 15.0) < 1e-9;
    return onFace == 1;
  };
  auto         matches = search->Search(target, positions, normals);
  unsigned int checked = 0;
  for (itk::SizeValueType s = 0; s < matches.size(); ++s)
  {
    const auto v = target.SurfaceVertices[s];
    if (!faceCentre(v))
      continue;
    ASSERT_TRUE(matches[s].Found) << "vertex " << v;
    // Located between the profile's samples (step 0.5 mm) to a small fraction of a sample.
    EXPECT_NEAR(matches[s].Distance, 3.0, 0.02) << "vertex " << v;
    EXPECT_NEAR(matches[s].Point.EuclideanDistanceTo(positions[v] + normals[v] * 3.0), 0.0, 0.02);
    ++checked;
  }
  EXPECT_EQ(checked, 6u * 4u); // 2 x 2 interior vertices per face
  // The wrong sign, the wrong inside range, too short an extent, a disabled region: no matches.
  for (int variant = 0; variant < 4; ++variant)
  {
    auto q = p;
    if (variant == 0)
      q.GradientSign = -1;
    if (variant == 1)
      q.InsideMinimum = 500;
    if (variant == 2)
      q.Extent = 2.0;
    search->SetSurfaceParameters(Surface::Epicardium, q);
    search->SetRegionParameters(0, SearchType::RegionParameters{ variant == 3 ? 0.0 : 1.0, 1.0 });
    matches = search->Search(target, positions, normals);
    unsigned int found = 0;
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
      found += matches[s].Found && faceCentre(target.SurfaceVertices[s]);
    EXPECT_EQ(found, 0u) << "variant " << variant;
  }
  // Profiles that leave the image: a small (blank) image over one corner of the cube only; no crash, nothing
  // found. An image beside the cube that it does not reach at all is an error, not an empty search.
  search->SetRegionParameters(0, SearchType::RegionParameters{ 1.0, 1.0 });
  search->SetSurfaceParameters(Surface::Epicardium, p);
  auto small = ImageType::New();
  small->SetRegions(itk::Size<3>{ { 16, 16, 16 } }); // centres -29.5 .. -14.5: the corner at -15
  small->SetOrigin(origin);
  small->Allocate(true);
  matches = search->Search(search->Bind(small, model, topology), positions, normals);
  for (const auto & m : matches)
    EXPECT_FALSE(m.Found);
  auto beside = ImageType::New();
  beside->SetRegions(itk::Size<3>{ { 14, 14, 14 } }); // voxels end at -16 mm, 1 mm short of the corner
  beside->SetOrigin(origin);
  beside->Allocate(true);
  const auto besideTarget = search->Bind(beside, model, topology);
  EXPECT_NE(
    dbm_test::ExceptionText([&] { search->Search(besideTarget, positions, normals); }).find("lies entirely outside"),
    std::string::npos);
  // A target not made by Bind is named, not dereferenced.
  EXPECT_NE(dbm_test::ExceptionText([&] {
              search->Search(SearchType::Target{}, positions, normals);
            }).find("make it with Bind()"),
            std::string::npos);
}

namespace
{
// The cube model (CubeModel(3)) in a step at |x|_inf = 18 mm, except for a pocket (6 x 6 mm across) in front of the
// face vertex (15, 5, 5), where the step lies at x = 24: that vertex's profile sees a lone edge 6 mm beyond the one
// its neighbours see (all their matches lie on the plane x = 18), on a 1 mm grid.
struct PocketCube
{
  ModelType::Pointer                  Model = CubeModel(3);
  ImageType::Pointer                  Image = GridImage([](const ImageType::PointType & p) {
    const double r = std::max({ std::abs(p[0]), std::abs(p[1]), std::abs(p[2]) });
    const bool   pocket = p[0] > 0.0 && std::abs(p[1] - 5.0) < 3.0 && std::abs(p[2] - 5.0) < 3.0;
    return 100.0 + 700.0 * Step(r - (pocket ? 24.0 : 18.0));
  });
  itk::TetrahedralMeshTopology        Topology{ Model };
  std::vector<ModelType::PointType>   Rest = itk::TetrahedralMeshTopology::GetPositions(Model);
  std::vector<SearchType::VectorType> Normals = Topology.ComputeVertexNormals(Rest);
};
} // namespace

TEST(BoundaryPointSearch, DropsAMatchItsNeighboursDoNotSee)
{
  const PocketCube cube;
  const auto &     rest = cube.Rest;
  const auto &     normals = cube.Normals;
  auto             search = SearchType::New();
  auto             p = RisingEdge(10.0);
  EXPECT_EQ(p.NeighbourhoodTolerance, 0.0); // off by default
  search->SetSurfaceParameters(Surface::Epicardium, p);
  const auto target = search->Bind(cube.Image, cube.Model, cube.Topology);
  const auto isVertex = [&](itk::IdentifierType v, double x, double y, double z) {
    return rest[v].EuclideanDistanceTo(ModelType::PointType(std::array<double, 3>{ { x, y, z } }.data())) < 1e-9;
  };
  // A face vertex moved 5 mm into the cube: its match is 8 mm away, but on its neighbours' plane, so it stays.
  auto positions = rest;
  for (itk::IdentifierType v = 0; v < positions.size(); ++v)
  {
    if (isVertex(v, 15.0, -5.0, -5.0))
    {
      positions[v][0] = 10.0;
    }
  }
  // Each case: the tolerance (spacings along the normal), whether the pocket vertex keeps its match at 9 mm.
  for (const auto & c : { std::make_pair(0.0, true), std::make_pair(3.0, false), std::make_pair(7.0, true) })
  {
    p.NeighbourhoodTolerance = c.first;
    search->SetSurfaceParameters(Surface::Epicardium, p);
    const auto   matches = search->Search(target, positions, normals);
    unsigned int checked = 0;
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
    {
      const auto v = target.SurfaceVertices[s];
      if (!FaceCentre(rest[v]))
      {
        continue;
      }
      ++checked;
      if (isVertex(v, 15.0, 5.0, 5.0))
      {
        EXPECT_EQ(matches[s].Found, c.second) << "tolerance " << c.first;
        if (c.second)
        {
          EXPECT_NEAR(matches[s].Distance, 9.0, 0.05) << "tolerance " << c.first;
        }
        continue;
      }
      // Every other face vertex keeps its match on the step, the moved one too (its neighbours see the same plane;
      // the pocket shifts a neighbour's mean by 6 mm / (number of neighbours)).
      ASSERT_TRUE(matches[s].Found) << "vertex " << v << ", tolerance " << c.first;
      EXPECT_NEAR(matches[s].Distance, isVertex(v, 15.0, -5.0, -5.0) ? 8.0 : 3.0, 0.05)
        << "vertex " << v << ", tolerance " << c.first;
    }
    EXPECT_EQ(checked, 6u * 4u);
  }
  p.NeighbourhoodTolerance = -1.0;
  search->SetSurfaceParameters(Surface::Epicardium, p);
  EXPECT_NE(dbm_test::ExceptionText([&] { search->Search(target, rest, normals); })
              .find("neighbourhood tolerance -1 of the itk::BoundaryPointSearchEnums::SurfaceClass::Epicardium must be "
                    "non-negative"),
            std::string::npos);
  p.NeighbourhoodTolerance = std::numeric_limits<double>::infinity();
  search->SetSurfaceParameters(Surface::Epicardium, p);
  EXPECT_NE(
    dbm_test::ExceptionText([&] { search->Search(target, rest, normals); })
      .find("neighbourhood tolerance inf of the itk::BoundaryPointSearchEnums::SurfaceClass::Epicardium must be "
            "non-negative and finite"),
    std::string::npos);
}

// Search() in two parts (SearchVertices, CheckNeighbourhoods) for a caller that keeps matches: the vertices not asked
// for keep what they held, the others get what Search() finds before its neighbourhood check, and the check then
// gives Search()'s result; a match within a smaller extent is what that smaller search finds.
TEST(BoundaryPointSearch, SearchesTheVerticesAskedForAndKeepsTheOthers)
{
  // With a tolerance of 3 spacings the neighbourhood check drops the pocket vertex's match.
  const PocketCube cube;
  auto             search = SearchType::New();
  auto             p = RisingEdge(10.0);
  p.NeighbourhoodTolerance = 3.0;
  search->SetSurfaceParameters(Surface::Epicardium, p);
  const auto   target = search->Bind(cube.Image, cube.Model, cube.Topology);
  const auto & rest = cube.Rest;
  const auto & normals = cube.Normals;
  const auto   size = target.SurfaceVertices.size();
  const auto   all = search->Search(target, rest, normals);
  // Every vertex, without the check: the pocket vertex keeps its match there.
  std::vector<SearchType::Match> raw(size);
  search->SearchVertices(target, rest, normals, 1.0, std::vector<char>(size, 1), raw);
  unsigned int pocket = 0, found = 0;
  for (itk::SizeValueType s = 0; s < size; ++s)
  {
    found += raw[s].Found;
    const auto & x = rest[target.SurfaceVertices[s]];
    if (std::abs(x[0] - 15.0) < 1e-9 && std::abs(x[1] - 5.0) < 1e-9 && std::abs(x[2] - 5.0) < 1e-9)
    {
      ++pocket;
      EXPECT_TRUE(raw[s].Found);
      EXPECT_NEAR(raw[s].Distance, 9.0, 0.05);
      EXPECT_FALSE(all[s].Found);
    }
    if (all[s].Found)
    {
      ASSERT_TRUE(raw[s].Found) << "surface vertex " << s;
      EXPECT_EQ(raw[s].Distance, all[s].Distance) << "surface vertex " << s;
      EXPECT_EQ(raw[s].Point, all[s].Point) << "surface vertex " << s;
    }
  }
  EXPECT_EQ(pocket, 1u);
  EXPECT_GT(found, size / 4);
  auto checked = raw;
  search->CheckNeighbourhoods(target, normals, checked);
  for (itk::SizeValueType s = 0; s < size; ++s)
  {
    EXPECT_EQ(checked[s].Found, all[s].Found) << "surface vertex " << s;
  }
  // Every other vertex asked for; the rest keep a match they were given.
  SearchType::Match given;
  given.Found = true;
  given.Distance = -123.0;
  std::vector<SearchType::Match> some(size, given);
  std::vector<char>              which(size, 0);
  for (itk::SizeValueType s = 0; s < size; s += 2)
  {
    which[s] = 1;
  }
  search->SearchVertices(target, rest, normals, 1.0, which, some);
  for (itk::SizeValueType s = 0; s < size; ++s)
  {
    EXPECT_EQ(some[s].Found, which[s] ? raw[s].Found : true) << "surface vertex " << s;
    EXPECT_EQ(some[s].Distance, which[s] ? raw[s].Distance : -123.0) << "surface vertex " << s;
  }
  // The extent: the surface's 10 mm times the search's and the call's scales; a match within a smaller one is found
  // by that smaller search too (the face vertices' matches lie 3 mm out).
  search->SetExtentScale(2.0);
  EXPECT_EQ(search->GetExtent(target, 0, 0.25), 5.0);
  search->SetExtentScale(1.0);
  EXPECT_EQ(search->GetExtent(target, 0), 10.0);
  const auto   nearer = search->Search(target, rest, normals, 0.35);
  unsigned int faces = 0;
  for (itk::SizeValueType s = 0; s < size; ++s)
  {
    if (raw[s].Found && std::abs(raw[s].Distance) <= search->GetExtent(target, s, 0.35) && all[s].Found)
    {
      ++faces;
      ASSERT_TRUE(nearer[s].Found) << "surface vertex " << s;
      EXPECT_NEAR(nearer[s].Distance, raw[s].Distance, 1e-9) << "surface vertex " << s;
    }
  }
  EXPECT_GE(faces, 6u * 4u - 1u); // every face vertex but the pocket's, whose match lies 9 mm out
  EXPECT_NE(dbm_test::ExceptionText(
              [&] { search->SearchVertices(target, rest, normals, 1.0, std::vector<char>(size - 1, 1), some); })
              .find("which vertices to search (" + std::to_string(size - 1) + ") and the matches (" +
                    std::to_string(size) + ") must have one entry per surface vertex (" + std::to_string(size) + ")"),
            std::string::npos);
  EXPECT_NE(dbm_test::ExceptionText([&] {
              search->CheckNeighbourhoods(SearchType::Target(), normals, checked);
            }).find("the search target has no image"),
            std::string::npos);
}

TEST(BoundaryPointSearch, MatchesDoNotCrossTheWall)
{
  // A wall 6 mm thick (z from -3 to 3; the face z = -3 is endocardium, normal -z) in an image of layers along z:
  // blood below z = -14.5, myocardium up to 3.5, fat (bright) to 7.5, muscle above. Seen from the endocardium
  // (s along -z), the fat's outer edge at s = -10.5 has the endocardium's polarity and is nearer than the true
  // edge at s = +11.5: the plain nearest-first rule takes it, across the wall.
  auto model = dbm_test::Slab();
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto p = model->GetPoint(v);
    model->SetSurfaceTag(v,
                         p[2] < -2.9  ? static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV)
                         : p[2] > 2.9 ? static_cast<int>(itk::SurfaceTagFlag::Epicardium)
                                      : 0);
  }
  const auto                         image = GridImage([](const ImageType::PointType & p) {
    return 100.0 + 700.0 * (Step(-14.5 - p[2]) + Step(p[2] - 3.5) - Step(p[2] - 7.5));
  });
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         rest = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                         normals = topology.ComputeVertexNormals(rest);
  auto                               search = SearchType::New();
  search->SetSurfaceParameters(Surface::EndocardiumLV, RisingEdge(12.0));
  search->SetSurfaceParameters(Surface::Epicardium, SearchType::SurfaceParameters{ 0.0 });
  const auto target = search->Bind(image, model, topology);
  // Each case: the minimum wall, where the epicardium is (z), the match expected on the endocardium's face.
  struct Case
  {
    double minimum, epicardium, expected;
  };
  for (const Case c : { Case{ -1.0, 3.0, -10.5 },   // no constraint: across the wall
                        Case{ 1.0, 3.0, 11.5 },     // the scan stops 1 mm short of the epicardium
                        Case{ 0.0, 3.0, 11.5 },     // and at the epicardium itself
                        Case{ 1.0, -2.5, 11.5 },    // a collapsed wall (0.5 mm): no scan into it at all
                        Case{ 1.0, 10.0, -10.5 } }) // the fat edge inside a thicker wall is a match again
  {
    search->SetMinimumWallThickness(c.minimum);
    auto positions = rest;
    for (auto & p : positions)
    {
      if (p[2] > 2.9)
      {
        p[2] = c.epicardium;
      }
    }
    const auto   matches = search->Search(target, positions, normals);
    unsigned int checked = 0;
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
    {
      const auto & p = rest[target.SurfaceVertices[s]];
      if (!(p[2] < -2.9 && std::abs(p[0]) < 14.0 && std::abs(p[1]) < 14.0))
      {
        continue;
      }
      ASSERT_TRUE(matches[s].Found) << "minimum " << c.minimum << ", epicardium at " << c.epicardium;
      // Within 0.1 mm (the fat's two edges, 4 mm apart, shift each other's gradient peak by 0.06 mm); the two
      // candidates are 22 mm apart.
      EXPECT_NEAR(matches[s].Distance, c.expected, 0.1)
        << "minimum " << c.minimum << ", epicardium at " << c.epicardium;
      ++checked;
    }
    EXPECT_EQ(checked, 25u);
  }
}

TEST(BoundaryPointSearch, LocatesEdgesBetweenSamplesAndIgnoresNoise)
{
  auto                               model = CubeModel(15);
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         positions = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                         normals = topology.ComputeVertexNormals(positions);
  SearchType::SurfaceParameters      p;
  p.Extent = 8.0;
  p.GradientSign = +1;
  p.InsideMinimum = 0;
  p.InsideMaximum = 450;
  p.GradientThreshold = 100;
  // Edges that fall between samples: the error is a small fraction of the 0.5 mm step.
  for (const double offset : { 2.1, 3.25, -1.6 })
  {
    auto       search = SearchType::New();
    const auto target = search->Bind(StepImage(15.0 + offset), model, topology);
    search->SetSurfaceParameters(Surface::Epicardium, p);
    const auto   matches = search->Search(target, positions, normals);
    double       worst = 0.0;
    unsigned int checked = 0;
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
    {
      if (!FaceCentre(positions[target.SurfaceVertices[s]]))
        continue;
      ASSERT_TRUE(matches[s].Found);
      worst = std::max(worst, std::abs(matches[s].Distance - offset));
      ++checked;
    }
    EXPECT_GT(checked, 100u);
    EXPECT_LT(worst, 0.03) << "edge at " << offset << " mm";
  }
  // Noise of standard deviation 60 (SNR 12 for the step of 700): without smoothing the derivative of the noise
  // makes edges that the nearest-first rule takes; smoothed at half the spacing, the matches stay on the edge.
  auto   image = StepImage(18.0, 60.0, 5);
  double outliers[2] = { 0, 0 }, total = 0;
  for (const int smooth : { 0, 1 })
  {
    auto       search = SearchType::New();
    const auto target = search->Bind(image, model, topology);
    search->SetSurfaceParameters(Surface::Epicardium, p);
    if (!smooth)
      search->SetProfileSmoothing(0.0);
    EXPECT_DOUBLE_EQ(search->GetEffectiveProfileSmoothing(image), smooth ? 0.5 : 0.0);
    const auto matches = search->Search(target, positions, normals);
    total = 0;
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
    {
      if (!FaceCentre(positions[target.SurfaceVertices[s]]))
        continue;
      ++total;
      outliers[smooth] += !matches[s].Found || std::abs(matches[s].Distance - 3.0) > 1.0;
    }
  }
  std::cout << "matches more than 1 mm off or missing: " << outliers[0] << " of " << total << " unsmoothed, "
            << outliers[1] << " smoothed" << std::endl;
  EXPECT_LT(outliers[1], 0.02 * total);
  EXPECT_GT(outliers[0], 5 * outliers[1]);
}

namespace
{
// The search written the plain way, as an independent reference: the whole profile of every vertex sampled with
// ITK's LinearInterpolateImageFunction, smoothed, differentiated, then scanned nearest first.
std::vector<SearchType::Match>
PlainSearch(const SearchType & search, const ImageType * image, const SearchType::Target & target,
            const std::vector<ModelType::PointType> & positions, const std::vector<SearchType::VectorType> & normals)
{
  auto interpolator = itk::LinearInterpolateImageFunction<ImageType, double>::New();
  interpolator->SetInputImage(image);
  const double        h = search.GetProfileStep();
  const double        sigma = search.GetEffectiveProfileSmoothing(image);
  const int           r = sigma > 0.0 ? static_cast<int>(std::ceil(3.0 * sigma / h)) : 0;
  std::vector<double> kernel(2 * r + 1, 1.0);
  double              total = 0.0;
  for (int j = -r; j <= r && r > 0; ++j)
    total += kernel[j + r] = std::exp(-0.5 * (j * h / sigma) * (j * h / sigma));
  for (auto & w : kernel)
    w /= r > 0 ? total : 1.0;
  const auto                     spacing = image->GetSpacing();
  const double                   smallest = std::min({ spacing[0], spacing[1], spacing[2] });
  std::vector<SearchType::Match> matches(target.SurfaceVertices.size());
  for (itk::SizeValueType s = 0; s < matches.size(); ++s)
  {
    const auto   v = target.SurfaceVertices[s];
    const auto & p = search.GetSurfaceParameters(target.VertexSurface[s]);
    const int    n = static_cast<int>(std::floor(p.Extent * search.GetExtentScale() / h));
    if (n < 0 || !(p.Extent > 0.0))
      continue;
    const int margin = 2 + static_cast<int>(std::ceil(search.GetInsideOffset() / h)) + r;
    const int count = 2 * (n + margin) + 1, centre = n + margin;
    // Whole profile: raw samples, then smoothed; NaN marks a sample that is outside the image or not finite.
    const double        nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> raw(count, nan), profile(count, nan);
    const auto          first = positions[v] + normals[v] * (-centre * h), second = first + normals[v] * h;
    const auto          a = image->TransformPhysicalPointToContinuousIndex<double>(first);
    const auto          b = image->TransformPhysicalPointToContinuousIndex<double>(second);
    for (int k = 0; k < count; ++k)
    {
      itk::ContinuousIndex<double, 3> index;
      for (unsigned int d = 0; d < 3; ++d)
        index[d] = a[d] + k * (b[d] - a[d]);
      if (interpolator->IsInsideBuffer(index))
        raw[k] = interpolator->EvaluateAtContinuousIndex(index);
    }
    for (int k = r; k + r < count; ++k)
    {
      double sum = 0.0;
      for (int j = -r; j <= r; ++j)
        sum += kernel[j + r] * raw[k + j];
      profile[k] = sum; // NaN when any sample of its window is
    }
    const auto dI = [&](int k) { return (profile[k + 1] - profile[k - 1]) / (2.0 * h); };
    const auto oriented = [&](double g) { return p.GradientSign == 0 ? std::abs(g) : p.GradientSign * g; };
    const int  insideSteps = static_cast<int>(std::lround(search.GetInsideOffset() / h));
    int        best = -1;
    for (int offset = 0; offset <= n && best < 0; ++offset)
      for (const int sign : { 1, -1 })
      {
        const int k = centre + sign * offset;
        bool      ok = std::isfinite(profile[k - insideSteps]);
        for (int j = -2; j <= 2; ++j)
          ok = ok && std::isfinite(profile[k + j]);
        if (ok && oriented(dI(k)) > 0.0 && oriented(dI(k)) >= p.GradientThreshold &&
            oriented(dI(k)) >= oriented(dI(k - 1)) && oriented(dI(k)) > oriented(dI(k + 1)) &&
            profile[k - insideSteps] >= p.InsideMinimum && profile[k - insideSteps] <= p.InsideMaximum)
        {
          best = k;
          break;
        }
        if (offset == 0)
          break;
      }
    if (best < 0)
      continue;
    const double gm = dI(best - 1), g0 = dI(best), gp = dI(best + 1), c = gm - 2.0 * g0 + gp;
    auto &       m = matches[s];
    m.Found = true;
    m.Distance = (best - centre + (c != 0.0 ? std::max(-0.5, std::min(0.5, 0.5 * (gm - gp) / c)) : 0.0)) * h;
    m.Point = positions[v] + normals[v] * m.Distance;
    double along = 0.0;
    for (unsigned int i = 0; i < 3; ++i)
    {
      double dn = 0.0;
      for (unsigned int j = 0; j < 3; ++j)
        dn += normals[v][j] * image->GetDirection()(j, i);
      along += dn * dn * spacing[i] * spacing[i];
    }
    m.Weight = p.Weight * smallest * smallest / along;
  }
  return matches;
}
} // namespace

TEST(BoundaryPointSearch, AgreesWithAPlainSearchOnAnObliqueAnisotropicImage)
{
  // A rotated, anisotropic image whose region does not start at index 0, with a noisy spherical edge (radius
  // 13 mm), a slab of NaN voxels, and sides that the profiles of a 30 mm cube leave: every path of the search
  // (profiles inside, leaving the image, crossing invalid voxels, without a candidate) against the plain search.
  auto                   image = ImageType::New();
  ImageType::RegionType  region({ { 3, -2, 5 } }, { { 40, 44, 14 } });
  ImageType::SpacingType spacing;
  spacing[0] = 0.9;
  spacing[1] = 1.1;
  spacing[2] = 2.5;
  image->SetRegions(region);
  image->SetSpacing(spacing);
  const double             angle = 20.0 * M_PI / 180.0;
  ImageType::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = direction(1, 1) = std::cos(angle);
  direction(0, 1) = -std::sin(angle);
  direction(1, 0) = std::sin(angle);
  image->SetDirection(direction);
  ImageType::PointType origin; // the index (3, -2, 5) + (20, 22, 7) at (-3, 1, 0.5) mm: x spans about 36 mm
  for (unsigned int i = 0; i < 3; ++i)
  {
    const double centre[3] = { -3.0, 1.0, 0.5 }, index[3] = { 23.0, 20.0, 12.0 };
    origin[i] = centre[i];
    for (unsigned int j = 0; j < 3; ++j)
      origin[i] -= direction(i, j) * spacing[j] * index[j];
  }
  image->SetOrigin(origin);
  image->Allocate();
  std::mt19937                                 rng(7);
  std::normal_distribution<double>             noise(0.0, 25.0);
  itk::ImageRegionIteratorWithIndex<ImageType> it(image, region);
  for (; !it.IsAtEnd(); ++it)
  {
    ImageType::PointType x;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    const double radius = x.GetVectorFromOrigin().GetNorm();
    it.Set(it.GetIndex()[0] < 8 ? std::numeric_limits<float>::quiet_NaN()
                                : static_cast<float>(800.0 - 700.0 / (1.0 + std::exp(-(radius - 13.0))) + noise(rng)));
  }
  auto                                   model = CubeModel(4);
  const itk::TetrahedralMeshTopology     topology(model);
  auto                                   positions = itk::TetrahedralMeshTopology::GetPositions(model);
  auto                                   normals = topology.ComputeVertexNormals(positions);
  std::uniform_real_distribution<double> tilt(-0.4, 0.4), shift(-1.0, 1.0);
  for (itk::SizeValueType v = 0; v < positions.size(); ++v) // oblique normals, positions off the sample grid
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      normals[v][d] += tilt(rng);
      positions[v][d] += shift(rng);
    }
    normals[v].Normalize();
  }
  unsigned int found = 0, missed = 0;
  for (int variant = 0; variant < 3; ++variant)
  {
    auto                          search = SearchType::New();
    SearchType::SurfaceParameters p;
    p.Extent = 9.0;
    p.GradientSign = variant == 0 ? 0 : -1;
    p.GradientThreshold = variant == 2 ? 60.0 : 0.0;
    p.InsideMinimum = variant == 2 ? 500.0 : -1e300;
    p.Weight = 0.7;
    search->SetSurfaceParameters(Surface::Epicardium, p);
    search->SetProfileStep(variant == 1 ? 0.3 : 0.5);
    const auto target = search->Bind(image, model, topology);
    const auto matches = search->Search(target, positions, normals);
    const auto expected = PlainSearch(*search, image, target, positions, normals);
    ASSERT_EQ(matches.size(), expected.size());
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
    {
      ASSERT_EQ(matches[s].Found, expected[s].Found)
        << "variant " << variant << ", vertex " << target.SurfaceVertices[s];
      if (!expected[s].Found)
      {
        ++missed;
        continue;
      }
      ++found;
      EXPECT_NEAR(matches[s].Distance, expected[s].Distance, 1e-9) << "variant " << variant << ", vertex " << s;
      EXPECT_NEAR(matches[s].Point.EuclideanDistanceTo(expected[s].Point), 0.0, 1e-9);
      EXPECT_NEAR(matches[s].Weight, expected[s].Weight, 1e-12);
    }
  }
  // Both outcomes occur often enough for the comparison to mean something.
  std::cout << "matches compared: " << found << " found, " << missed << " not found" << std::endl;
  EXPECT_GT(found, 100u);
  EXPECT_GT(missed, 30u);
  // An inside offset on the wrong side is named.
  auto search = SearchType::New();
  search->SetInsideOffset(-1.0);
  const auto target = search->Bind(image, model, topology);
  EXPECT_NE(dbm_test::ExceptionText([&] { search->Search(target, positions, normals); }).find("inside offset -1"),
            std::string::npos);
}

TEST(SymmetricAffineICPRegistration, RecoversAKnownMotionOfAnImageMadeFromTheModel)
{
  // Image: the model's own wall, bright (coverage-weighted), in a 1 mm grid. Move the model by a known
  // similarity and register it back: the registration must undo the motion.
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  ModelType::Pointer model = source->GetOutput();
  auto               rasterizer = itk::MeshToImageRasterizer<ImageType>::New();
  rasterizer->SetInput(model);
  rasterizer->SetSize({ { 110, 110, 120 } });
  ImageType::PointType origin;
  origin[0] = origin[1] = -54.5;
  origin[2] = -74.5;
  rasterizer->SetOrigin(origin);
  rasterizer->SetOutputMode(itk::MeshToImageRasterizer<ImageType>::OutputModeType::Coverage);
  rasterizer->Update();
  ImageType::Pointer                  image = rasterizer->GetOutput();
  itk::ImageRegionIterator<ImageType> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    it.Set(100.0f + 800.0f * it.Get());

  const double          a = 12.0 * M_PI / 180.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()).toRotationMatrix();
  auto                  start = RegistrationType::TransformType::New();
  RegistrationType::TransformType::MatrixType       matrix;
  RegistrationType::TransformType::OutputVectorType shift;
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
      matrix(i, j) = 1.1 * R(i, j);
    shift[i] = (i == 0 ? 6.0 : i == 1 ? -4.0 : 3.0);
  }
  start->SetMatrix(matrix);
  start->SetOffset(shift);
  auto registration = RegistrationType::New();
  registration->SetInput(model);
  registration->SetImage(image);
  registration->SetInitialTransform(start);
  registration->SetFinalStage(RegistrationType::StageType::Similarity);
  registration->SetConvergenceTolerance(0.005); // noise-free: converge tightly
  registration->SetMaximumIterationsPerStage(100);
  SearchType::SurfaceParameters surface;
  surface.Extent = 15.0;
  surface.InsideMinimum = 500; // the model's side is the bright wall
  surface.GradientThreshold = 50;
  surface.GradientSign = -1;
  for (const auto s : { Surface::EndocardiumLV, Surface::Epicardium })
    registration->GetModifiableBoundarySearch()->SetSurfaceParameters(s, surface);
  unsigned int iterations = 0;
  auto         observer = itk::CStyleCommand::New();
  observer->SetCallback(
    [](itk::Object *, const itk::EventObject &, void * count) { ++*static_cast<unsigned int *>(count); });
  observer->SetClientData(&iterations);
  registration->AddObserver(itk::IterationEvent(), observer);
  registration->Update();
  // The generic model is a solid of revolution about z, so a rotation about z is invisible in the image: the
  // model must come back onto itself as a set, i.e. every vertex keeps its height and its radius.
  const auto * T = registration->GetTransform();
  double       worst = 0.0;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto p = model->GetPoint(v);
    const auto q = T->TransformPoint(p);
    worst = std::max({ worst, std::abs(q[2] - p[2]), std::abs(std::hypot(q[0], q[1]) - std::hypot(p[0], p[1])) });
  }
  std::cout << "worst height/radius error " << worst << " mm after " << registration->GetTotalIterations()
            << " iterations, mean match distance " << registration->GetMeanMatchDistance() << " mm over "
            << registration->GetNumberOfMatches() << " matches" << std::endl;
  EXPECT_LT(worst, 0.5); // mm, on a 1 mm grid
  EXPECT_EQ(iterations, registration->GetTotalIterations());
  EXPECT_GT(iterations, 3u);
  // The output model is the input moved by the transform, with every array kept.
  const ModelType * out = registration->GetOutput();
  EXPECT_LT(out->GetPoint(100).EuclideanDistanceTo(T->TransformPoint(model->GetPoint(100))), 1e-9);
  // Every array of the input, value for value (the model moves, its attributes do not).
  ASSERT_FALSE(model->GetCellArrays().empty());
  ASSERT_FALSE(model->GetPointArrays().empty());
  for (const auto * arrays : { &model->GetCellArrays(), &model->GetPointArrays() })
  {
    for (const auto & named : *arrays)
    {
      const bool cell = arrays == &model->GetCellArrays();
      ASSERT_TRUE(cell ? out->HasCellArray(named.first) : out->HasPointArray(named.first)) << named.first;
      const auto & kept = cell ? out->GetCellArray(named.first) : out->GetPointArray(named.first);
      EXPECT_EQ(kept.NumberOfComponents, named.second.NumberOfComponents) << named.first;
      EXPECT_EQ(kept.Values, named.second.Values) << named.first;
    }
  }
}

class SymmetricAffineICPRegistrationOnThePhantom : public ::testing::TestWithParam<Modality>
{};

TEST_P(SymmetricAffineICPRegistrationOnThePhantom, ReachesTheTrueBoundaries)
{
  const Modality modality = GetParam();
  auto           frame = Frame(modality);
  auto           source = itk::LeftVentricleModelSource::New();
  source->Update();
  const itk::CardiacPhantom * phantom = frame->GetModifiablePhantom();
  const double                inPlane = frame->GetSpacing()[0];
  // Poses at the limits of the stated range: rotations to 30 deg, offsets to 15 mm, scales 0.8 to 1.25.
  const double poses[4][3] = { { 0, 0, 1 }, { 30, 0, 1 }, { 15, 15, 0.8 }, { -20, 10, 1.25 } };
  for (const auto & pose : poses)
  {
    auto         start = StartPose(source->GetOutput(), phantom, pose[0], pose[1], pose[2]);
    auto         registration = Register(source->GetOutput(), frame->GetOutput(), modality, start);
    const double distance = MeanSurfaceDistance(registration->GetOutput(), phantom, 0.0);
    std::cout << "pose (" << pose[0] << " deg, " << pose[1] << " mm, x" << pose[2] << "): mean surface distance "
              << distance << " mm = " << distance / inPlane << " voxels, " << registration->GetTotalIterations()
              << " iterations" << std::endl;
    EXPECT_LT(distance, 1.5 * inPlane) << "pose " << pose[0] << " deg, " << pose[1] << " mm, x" << pose[2];
  }
}

INSTANTIATE_TEST_SUITE_P(Modalities, SymmetricAffineICPRegistrationOnThePhantom,
                         ::testing::Values(Modality::BrightBlood, Modality::BlackBlood, Modality::SPECT),
                         ::testing::PrintToStringParamName());

TEST(SymmetricAffineICPRegistration, BadInputGivesClearErrors)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  const auto flat = FlatImage();
  auto       registration = RegistrationType::New();
  registration->SetInput(source->GetOutput());
  registration->SetImage(flat);
  std::string text = dbm_test::ExceptionText([&] { registration->Update(); });
  EXPECT_NE(text.find("stage rigid, iteration 0: only 0 matches"), std::string::npos) << text;
  auto none = RegistrationType::New();
  none->SetInput(source->GetOutput());
  text = dbm_test::ExceptionText([&] { none->Update(); });
  EXPECT_NE(text.find("Input Image is required but not set"), std::string::npos) << text;
  // A base plane with a zero or non-finite normal is refused with both values (the deformable fit shares the check).
  ImageType::PointType   point;
  itk::Vector<double, 3> normal(0.0);
  point.Fill(1.0);
  text = dbm_test::ExceptionText([&] { registration->SetBasePlane(point, normal); });
  EXPECT_NE(text.find("base plane: point [1, 1, 1] and normal [0, 0, 0] must be finite, the normal non-zero"),
            std::string::npos)
    << text;
  EXPECT_FALSE(registration->GetHasBasePlane());
  normal[2] = -4.0;
  registration->SetBasePlane(point, normal);
  EXPECT_TRUE(registration->GetHasBasePlane());
  normal[2] = std::nan("");
  text = dbm_test::ExceptionText([&] { registration->SetApexPlane(point, normal); });
  EXPECT_NE(text.find("apex plane: point [1, 1, 1] and normal [0, 0, nan]"), std::string::npos) << text;
  EXPECT_FALSE(registration->GetHasApexPlane());
}

TEST(SymmetricAffineICPRegistration, ApexPlaneBoundsTheCavityOnOneSide)
{
  // A flat image gives no matches; the base plane holds the base where it is and a much stiffer apex plane 5 mm
  // above the cavity's tip (its lowest EndocardiumLV vertex) lifts the model: the rigid stage ends with the tip on
  // the apex plane and every vertex 5 mm higher (the base's pull is a millionth of the apex's). A plane below the
  // tip is not active: the model stays where it is.
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  const ModelType * model = source->GetOutput();
  double            tip = 1e300, base = 0.0;
  unsigned int      bases = 0;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto tag = model->GetSurfaceTag(v);
    if (tag & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV))
      tip = std::min(tip, model->GetPoint(v)[2]);
    if (tag & static_cast<int>(itk::SurfaceTagFlag::Base))
    {
      base += model->GetPoint(v)[2];
      ++bases;
    }
  }
  base /= bases;
  const auto flat = FlatImage();
  for (const double lift : { 5.0, -2.0 })
  {
    auto registration = RegistrationType::New();
    registration->SetInput(model);
    registration->SetImage(flat);
    registration->SetFinalStage(RegistrationType::StageType::Rigid);
    registration->SetConvergenceTolerance(1e-6);
    registration->SetMaximumIterationsPerStage(200);
    ImageType::PointType   point;
    itk::Vector<double, 3> up(0.0);
    up[2] = 1.0;
    point.Fill(0.0);
    point[2] = base;
    registration->SetBasePlane(point, up);
    point[2] = tip + lift;
    registration->SetApexPlane(point, 3.0 * up);
    registration->SetApexPlaneWeight(1e6);
    registration->Update();
    const double expected = std::max(lift, 0.0);
    double       lowest = 1e300;
    for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
    {
      const auto p = registration->GetOutput()->GetPoint(v);
      EXPECT_NEAR(p[2] - model->GetPoint(v)[2], expected, 1e-3) << lift << " vertex " << v;
      EXPECT_NEAR(p[0], model->GetPoint(v)[0], 1e-3);
      EXPECT_NEAR(p[1], model->GetPoint(v)[1], 1e-3);
      if (model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV))
        lowest = std::min(lowest, p[2]);
    }
    EXPECT_NEAR(lowest, tip + expected, 1e-3) << lift;
    EXPECT_FALSE(registration->GetReachedIterationLimit());
  }
}

TEST(SymmetricAffineICPRegistration, ReportsProgressAndAborts)
{
  const auto frame = dbm_registration::Frame(dbm_registration::Modality::SPECT);
  auto       source = itk::LeftVentricleModelSource::New();
  source->Update();
  auto registration = RegistrationType::New();
  registration->SetInput(source->GetOutput());
  registration->SetImage(frame->GetOutput());
  registration->SetInitialTransform(
    dbm_registration::StartPose(source->GetOutput(), frame->GetModifiablePhantom(), 10.0, 5.0, 1.0));
  registration->SetMaximumIterationsPerStage(4);
  registration->SetConvergenceTolerance(0.0); // every stage runs its 4 iterations
  dbm_registration::Configure(registration->GetModifiableBoundarySearch(), dbm_registration::Modality::SPECT, 24.0);
  const dbm_test::ProgressRecorder recorder(registration);
  registration->Update();
  EXPECT_EQ(registration->GetTotalIterations(), 12u);
  const auto & progress = recorder.Values();
  ASSERT_FALSE(progress.empty());
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  // After iteration 1 of the similarity stage: 6 of the 12 iterations of the budget.
  EXPECT_TRUE(std::any_of(progress.begin(), progress.end(), [](float f) { return std::abs(f - 0.5f) < 1e-6f; }));

  // Abort in the similarity stage: a ProcessAborted that says where, and no output is taken for a result.
  auto abortAt = itk::CStyleCommand::New();
  abortAt->SetCallback([](itk::Object * caller, const itk::EventObject &, void *) {
    auto * r = static_cast<RegistrationType *>(caller);
    if (r->GetCurrentStage() == RegistrationType::StageType::Similarity && r->GetCurrentIteration() == 1)
      r->AbortGenerateDataOn();
  });
  registration->AddObserver(itk::IterationEvent(), abortAt);
  registration->SetMaximumIterationsPerStage(5);
  const std::string where = dbm_test::ExceptionText<itk::ProcessAborted>([&] { registration->Update(); });
  EXPECT_NE(where.find("aborted at stage 1, iteration 2"), std::string::npos) << where;
  EXPECT_EQ(registration->GetTotalIterations(), 7u); // 5 rigid, 2 similarity
  // The next update starts afresh and completes.
  registration->RemoveAllObservers();
  registration->Update();
  EXPECT_EQ(registration->GetTotalIterations(), 15u);
}

TEST(SymmetricAffineICPRegistration, LeastSquaresShrinksTheModelOnNoisyImages)
{
  // Section 3.2 on a very noisy image (SNR 1) with a permissive boundary criterion (any gradient, no
  // intensity range), so that matches are mostly noise: least squares ends with a smaller model than the
  // symmetric criterion, in both bright-blood MR and SPECT. (The filter estimates each iteration's transform
  // from the model's own vertices, not incrementally, so the shrink does not compound into a collapse here;
  // see PointSetTransformEstimation.IncrementalLeastSquaresIcpCollapses for the collapse itself.)
  for (const Modality modality : { Modality::BrightBlood, Modality::SPECT })
  {
    auto source = SourceType::New();
    source->SetGridPreset(modality == Modality::SPECT ? SourceType::GridPresetType::SPECT64
                                                      : SourceType::GridPresetType::BFFE256x256x18);
    if (modality != Modality::SPECT)
    {
      itk::Size<3> size = source->GetSize();
      size[0] = size[1] = 128;
      source->SetSizeKeepingCentre(size);
    }
    source->SetNoise(SourceType::NoiseType::Gaussian);
    source->SetSignalToNoiseRatio(1.0);
    source->Update();
    auto model = itk::LeftVentricleModelSource::New();
    model->Update();
    auto   start = StartPose(model->GetOutput(), source->GetModifiablePhantom(), 10.0, 5.0, 1.0);
    double det[2];
    for (const auto criterion :
         { RegistrationType::CriterionType::LeastSquares, RegistrationType::CriterionType::Symmetric })
    {
      auto registration = RegistrationType::New();
      registration->SetInput(model->GetOutput());
      registration->SetImage(source->GetOutput());
      registration->SetInitialTransform(start);
      registration->SetCriterion(criterion);
      registration->SetMaximumIterationsPerStage(40);
      SearchType::SurfaceParameters p;
      p.Extent = 25.0;
      for (const auto s : { Surface::EndocardiumLV, Surface::Epicardium })
        registration->GetModifiableBoundarySearch()->SetSurfaceParameters(s, p);
      registration->Update();
      const bool ls = criterion == RegistrationType::CriterionType::LeastSquares;
      det[ls ? 0 : 1] = vnl_det(registration->GetTransform()->GetMatrix().GetVnlMatrix());
    }
    std::cout << (modality == Modality::SPECT ? "SPECT" : "bright blood") << ": det A least squares " << det[0]
              << ", symmetric " << det[1] << std::endl;
    EXPECT_LT(det[0], det[1] - 0.03);
    EXPECT_GT(det[1], 0.8);
  }
}

TEST(SymmetricAffineICPRegistration, ChangingTheSearchOrTheStartTransformRunsItAgain)
{
  const auto frame = dbm_registration::Frame(dbm_registration::Modality::SPECT);
  auto       source = itk::LeftVentricleModelSource::New();
  source->Update();
  const auto start = dbm_registration::StartPose(source->GetOutput(), frame->GetModifiablePhantom(), 0.0, 0.0, 1.0);
  auto       registration = RegistrationType::New();
  registration->SetInput(source->GetOutput());
  registration->SetImage(frame->GetOutput());
  registration->SetInitialTransform(start);
  registration->SetMaximumIterationsPerStage(3);
  dbm_registration::Configure(registration->GetModifiableBoundarySearch(), dbm_registration::Modality::SPECT, 24.0);
  dbm_test::RunCounter runs(registration);
  registration->Update();
  registration->Update();
  EXPECT_EQ(runs.Runs(), 1u);
  registration->GetModifiableBoundarySearch()->SetProfileStep(0.25);
  registration->Update();
  EXPECT_EQ(runs.Runs(), 2u);
  const auto                                        before = registration->GetOutput()->GetPoint(0);
  RegistrationType::TransformType::OutputVectorType shift;
  shift.Fill(2.0);
  start->Translate(shift);
  registration->Update();
  EXPECT_EQ(runs.Runs(), 3u);
  EXPECT_GT(registration->GetOutput()->GetPoint(0).EuclideanDistanceTo(before), 0.0);
  registration->Update();
  EXPECT_EQ(runs.Runs(), 3u);
}

TEST(BoundaryPointSearch, PlacesASurfaceWithinAThickSliceByItsPartialVolume)
{
  // A cup of myocardium (100) around a cavity of blood (800): |x|, |y| < 10 mm above a floor at z_f, imaged in 10 mm
  // slices (centres z = -35 ... 35) of 1 mm pixels, each the exact mean over its slab. The model's floor is at
  // z = -5, the middle of a slab, its wall 20 mm thick below. The floor's matches must be z_f, wherever it lies in
  // the slabs, exactly: the gradient across the slices does not resolve it, the slabs' means do.
  auto                                                          block = dbm_test::CubeBlock(10, 5.0, false, -25.0);
  const auto                                                    all = itk::TetrahedralMeshTopology::GetPositions(block);
  std::vector<ModelType::PointType>                             points;
  std::vector<itk::BiomechanicalModel::TetrahedronConnectivity> tets;
  std::map<itk::IdentifierType, itk::IdentifierType>            renumbered;
  for (const auto & tet : block->GetTetrahedra())
  {
    ModelType::PointType centroid;
    centroid.Fill(0.0);
    for (const auto v : tet)
      for (unsigned int d = 0; d < 3; ++d)
        centroid[d] += 0.25 * all[v][d];
    if (std::abs(centroid[0]) < 10.0 && std::abs(centroid[1]) < 10.0 && centroid[2] > -5.0)
      continue; // the cavity
    auto kept = tet;
    for (auto & v : kept)
    {
      const auto it = renumbered.emplace(v, points.size());
      if (it.second)
        points.push_back(all[v]);
      v = it.first->second;
    }
    tets.push_back(kept);
  }
  auto model = ModelType::New();
  model->SetGeometry(points, tets);
  model->InitializeStandardAttributes();
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto p = model->GetPoint(v);
    const bool cavity = std::abs(p[0]) <= 10.0 + 1e-9 && std::abs(p[1]) <= 10.0 + 1e-9 && p[2] >= -5.0 - 1e-9;
    model->SetSurfaceTag(
      v, static_cast<int>(cavity ? itk::SurfaceTagFlag::EndocardiumLV : itk::SurfaceTagFlag::Epicardium));
  }
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         rest = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                         normals = topology.ComputeVertexNormals(rest);
  const double                       blood = 800.0, myocardium = 100.0;
  const auto                         cup = [&](double floor) { // slices centred at z = -35 ... 35
    return GridImage(
      [&](const ImageType::PointType & p) {
        const double above = std::max(0.0, std::min(1.0, (p[2] + 5.0 - floor) / 10.0)); // of the slab, blood
        const bool   inside = std::abs(p[0]) < 10.0 && std::abs(p[1]) < 10.0;
        return inside ? myocardium + (blood - myocardium) * above : myocardium;
      },
      8,
      10.0);
  };
  auto search = SearchType::New();
  auto plain = SearchType::New();
  auto endocardium = RisingEdge(12.0);
  plain->SetSurfaceParameters(Surface::EndocardiumLV, endocardium);
  plain->SetSurfaceParameters(Surface::Epicardium, SearchType::SurfaceParameters{ 0.0 });
  endocardium.SlabBeyondLevel = blood;
  endocardium.SlabInsideLevel = myocardium;
  endocardium.Weight = 0.8;
  search->SetSurfaceParameters(Surface::EndocardiumLV, endocardium);
  search->SetSurfaceParameters(Surface::Epicardium, SearchType::SurfaceParameters{ 0.0 });
  search->SetSlabWeight(0.25);
  const auto onFloor = [](const ModelType::PointType & p) { // away from its edges
    return std::abs(p[2] + 5.0) < 1e-9 && std::abs(p[0]) < 6.0 && std::abs(p[1]) < 6.0;
  };
  // Floors inside the vertex's slab (-10 to 0), on its edges, and in the slabs on either side.
  for (const double floor : { -5.0, -7.5, -2.2, -9.1, -0.6, -10.0, 0.0, -12.0, 3.4 })
  {
    const auto   image = cup(floor);
    const auto   target = search->Bind(image, model, topology);
    const auto   matches = search->Search(target, rest, normals);
    unsigned int checked = 0;
    for (itk::SizeValueType s = 0; s < matches.size(); ++s)
    {
      if (!onFloor(rest[target.SurfaceVertices[s]]))
        continue;
      ASSERT_TRUE(matches[s].Found) << "floor " << floor;
      EXPECT_NEAR(matches[s].Point[2], floor, 1e-3) << "floor " << floor;
      EXPECT_NEAR(matches[s].Distance, floor + 5.0, 1e-3) << "floor " << floor; // along the normal, +z
      EXPECT_DOUBLE_EQ(matches[s].Weight, 0.8 * 0.25);
      ++checked;
    }
    EXPECT_EQ(checked, 9u) << "floor " << floor;
  }
  // A floor 3 mm thick: with the surface at -7.5 the slab from -10 to 0 holds 2.5 mm of wall below it, more than
  // the 0.5 mm of model left there, so the slab may hold what lies behind the wall and no partial-volume match is
  // made: the matches are the plain search's.
  auto thin = rest;
  for (auto & p : thin)
    if (p[2] < -5.0 - 1e-9)
      p[2] = -8.0 + (p[2] + 25.0) * 0.01;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
    model->SetPoint(v, thin[v]);
  const itk::TetrahedralMeshTopology thinTopology(model);
  const auto                         thinNormals = thinTopology.ComputeVertexNormals(thin);
  const auto                         image = cup(-7.5);
  const auto                         target = search->Bind(image, model, thinTopology);
  const auto                         matches = search->Search(target, thin, thinNormals);
  const auto   plainMatches = plain->Search(plain->Bind(image, model, thinTopology), thin, thinNormals);
  unsigned int checked = 0;
  for (itk::SizeValueType s = 0; s < matches.size(); ++s)
  {
    if (!onFloor(rest[target.SurfaceVertices[s]]))
      continue;
    EXPECT_EQ(matches[s].Found, plainMatches[s].Found);
    EXPECT_EQ(matches[s].Distance, plainMatches[s].Distance);
    ++checked;
  }
  EXPECT_EQ(checked, 9u);
  // Parameters that cannot mean anything are errors that name them.
  const auto fails = [&](const std::string & expected) {
    EXPECT_NE(dbm_test::ExceptionText([&] { search->Search(target, thin, thinNormals); }).find(expected),
              std::string::npos)
      << expected;
  };
  search->SetSlabWeight(-1.0);
  fails("slab weight -1 must be non-negative and finite");
  search->SetSlabWeight(0.25);
  search->SetSlabMinimumCosine(0.0);
  fails("slab minimum cosine 0 must lie in (0, 1]");
  search->SetSlabMinimumCosine(0.7);
  endocardium.SlabBeyondLevel = std::numeric_limits<double>::quiet_NaN();
  search->SetSurfaceParameters(Surface::EndocardiumLV, endocardium);
  fails("slab levels beyond nan and inside 100 of the itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumLV "
        "must be finite");
}
