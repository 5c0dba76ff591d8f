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
#include "itkMeshToImageRasterizer.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkStreamingImageFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace
{
using ModelType = itk::BiomechanicalModel;
using IdImageType = itk::Image<int, 3>;
using RasterizerType = itk::MeshToImageRasterizer<IdImageType>;
using itk::TetrahedronGeometry;
using itk::SizeValueType;

IdImageType::Pointer
Rasterize(const ModelType * model, const itk::ImageBase<3> * reference)
{
  auto rasterizer = RasterizerType::New();
  rasterizer->SetInput(model);
  rasterizer->SetReferenceImage(reference);
  rasterizer->Update();
  return rasterizer->GetOutput();
}

IdImageType::Pointer
Grid(const itk::Size<3> & size, const itk::Vector<double, 3> & spacing, const itk::Point<double, 3> & origin,
     const IdImageType::DirectionType & direction)
{
  auto image = IdImageType::New();
  image->SetRegions(size);
  IdImageType::SpacingType s;
  for (unsigned int d = 0; d < 3; ++d)
  {
    s[d] = spacing[d];
  }
  image->SetSpacing(s);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  return image;
}

IdImageType::DirectionType
Oblique()
{
  // Rotation of 30 deg about (1, 2, 3)/|.|.
  itk::Vector<double, 3> a;
  a[0] = 1;
  a[1] = 2;
  a[2] = 3;
  a.Normalize();
  const double               c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  IdImageType::DirectionType r;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      r(i, j) = (i == j ? c : 0.0) + (1 - c) * a[i] * a[j];
  r(0, 1) -= s * a[2];
  r(0, 2) += s * a[1];
  r(1, 0) += s * a[2];
  r(1, 2) -= s * a[0];
  r(2, 0) -= s * a[1];
  r(2, 1) += s * a[0];
  return r;
}

// Brute force, independent of the scanline: barycentric coordinates of every voxel centre in every
// tetrahedron whose box contains it (tetrahedra binned on a coarse grid). Returns, per voxel, the containing
// tetrahedron when the centre is clearly inside one (all coordinates > tol), -1 when clearly outside all,
// and -2 when it is within tol of some tetrahedron's face (a tie, decided by the rule, not checked here).
// The rasterizer snaps vertices to 1/65536 voxel, which moves barycentric coordinates by up to about 1e-5 in
// thin tetrahedra: centres closer than tol = 1e-4 to a face count as ties.
std::vector<int>
BruteForce(const ModelType * model, const IdImageType * grid, double tol)
{
  const auto p = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto tets = model->GetTetrahedra();
  const auto region = grid->GetLargestPossibleRegion();
  // Index-space boxes of the tetrahedra, binned by 8^3-voxel blocks.
  std::map<std::array<long, 3>, std::vector<unsigned int>> bins;
  for (unsigned int c = 0; c < tets.size(); ++c)
  {
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for (const auto v : tets[c])
    {
      const auto ci = grid->TransformPhysicalPointToContinuousIndex<double>(p[v]);
      for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::min(lo[d], ci[d]);
        hi[d] = std::max(hi[d], ci[d]);
      }
    }
    for (long a = static_cast<long>(std::floor(lo[0] / 8)); a <= static_cast<long>(std::floor(hi[0] / 8)); ++a)
      for (long b = static_cast<long>(std::floor(lo[1] / 8)); b <= static_cast<long>(std::floor(hi[1] / 8)); ++b)
        for (long e = static_cast<long>(std::floor(lo[2] / 8)); e <= static_cast<long>(std::floor(hi[2] / 8)); ++e)
          bins[{ a, b, e }].push_back(c);
  }
  std::vector<int>                                    result(region.GetNumberOfPixels(), -1);
  itk::ImageRegionConstIteratorWithIndex<IdImageType> it(grid, region);
  SizeValueType                                       i = 0;
  for (; !it.IsAtEnd(); ++it, ++i)
  {
    const auto idx = it.GetIndex();
    const auto found = bins.find({ static_cast<long>(std::floor(idx[0] / 8.0)),
                                   static_cast<long>(std::floor(idx[1] / 8.0)),
                                   static_cast<long>(std::floor(idx[2] / 8.0)) });
    if (found == bins.end())
    {
      continue;
    }
    itk::Point<double, 3> x;
    grid->TransformIndexToPhysicalPoint(idx, x);
    for (const unsigned int c : found->second)
    {
      const auto l =
        TetrahedronGeometry::BarycentricCoordinates(x, p[tets[c][0]], p[tets[c][1]], p[tets[c][2]], p[tets[c][3]]);
      const double m = std::min({ l[0], l[1], l[2], l[3] });
      if (m > tol && result[i] == -1)
      {
        result[i] = static_cast<int>(c);
      }
      else if (std::abs(m) <= tol)
      {
        result[i] = -2;
        break;
      }
    }
  }
  return result;
}

void
ExpectMatchesBruteForce(const ModelType * model, const IdImageType * grid, const char * what)
{
  auto         ids = Rasterize(model, grid);
  const auto   truth = BruteForce(model, grid, 1e-4);
  unsigned int inside = 0, ties = 0, wrong = 0;
  const int *  out = ids->GetBufferPointer();
  for (SizeValueType i = 0; i < truth.size(); ++i)
  {
    if (truth[i] == -2)
    {
      ++ties;
      continue;
    }
    inside += truth[i] >= 0;
    if (out[i] != truth[i])
    {
      ++wrong;
      const auto idx = ids->ComputeIndex(i);
      std::cout << "voxel " << idx << ": rasterizer " << out[i] << ", brute force " << truth[i] << std::endl;
    }
  }
  EXPECT_EQ(wrong, 0u) << what;
  EXPECT_GT(inside, 1000u) << what;
  std::cout << what << ": " << inside << " voxel centres inside, " << ties << " within 1e-4 of a face" << std::endl;
}

// How many tetrahedra claim each voxel centre (through the shared scanline numerics, not the filter).
std::vector<unsigned int>
ClaimCounts(const ModelType * model, const IdImageType * grid)
{
  const auto                p = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                tets = model->GetTetrahedra();
  const auto                region = grid->GetLargestPossibleRegion();
  std::vector<unsigned int> counts(region.GetNumberOfPixels(), 0);
  for (const auto & t : tets)
  {
    std::array<itk::TetrahedronRasterization::Coordinate, 4> v;
    for (unsigned int k = 0; k < 4; ++k)
    {
      const auto ci = grid->TransformPhysicalPointToContinuousIndex<double>(p[t[k]]);
      v[k] = { ci[0], ci[1], ci[2] };
    }
    itk::TetrahedronRasterization::ForEachVoxelCentre(
      itk::TetrahedronRasterization::Prepare(v, t), region, [&](const itk::Index<3> & idx) {
        ++counts[grid->ComputeOffset(idx)];
      });
  }
  return counts;
}
} // namespace

TEST(MeshToImageRasterizer, MatchesBruteForceOnTheGenericModel)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  itk::Point<double, 3> origin;
  // bFFE-like: 256 x 256 x 18, 1.3 x 1.3 x 6 mm, axis-aligned around the model.
  origin[0] = origin[1] = -0.5 * 255 * 1.3 + 0.37;
  origin[2] = -70.0;
  IdImageType::DirectionType identity;
  identity.SetIdentity();
  ExpectMatchesBruteForce(
    source->GetOutput(),
    Grid({ { 256, 256, 18 } }, itk::Vector<double, 3>(std::array<double, 3>{ 1.3, 1.3, 6.0 }.data()), origin, identity),
    "256x256x18");
  // Oblique and anisotropic.
  origin.Fill(-40.0);
  ExpectMatchesBruteForce(
    source->GetOutput(),
    Grid({ { 90, 80, 40 } }, itk::Vector<double, 3>(std::array<double, 3>{ 1.1, 0.9, 2.7 }.data()), origin, Oblique()),
    "oblique 90x80x40");
}

TEST(MeshToImageRasterizer, WatertightWhereFacesPassThroughVoxelCentres)
{
  // Cubes of 4 voxels on a unit grid: their faces, edges and vertices hold many voxel centres. With the
  // half-open rule every centre of [0, 4n) is claimed once and no other: exactly the volume in voxels.
  for (const bool five : { false, true })
  {
    const unsigned int    n = 3;
    auto                  model = dbm_test::CubeBlock(n, 4.0, five);
    itk::Point<double, 3> origin;
    origin.Fill(-3.0);
    IdImageType::DirectionType identity;
    identity.SetIdentity();
    auto         grid = Grid({ { 20, 20, 20 } }, itk::Vector<double, 3>(1.0), origin, identity);
    const auto   counts = ClaimCounts(model, grid);
    unsigned int claimed = 0, twice = 0, misplaced = 0;
    itk::ImageRegionConstIteratorWithIndex<IdImageType> it(grid, grid->GetLargestPossibleRegion());
    for (SizeValueType i = 0; !it.IsAtEnd(); ++it, ++i)
    {
      itk::Point<double, 3> x;
      grid->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      const bool expected = x[0] >= 0 && x[0] < 4.0 * n && x[1] >= 0 && x[1] < 4.0 * n && x[2] >= 0 && x[2] < 4.0 * n;
      claimed += counts[i];
      twice += counts[i] > 1;
      misplaced += (counts[i] == 1) != expected;
    }
    EXPECT_EQ(twice, 0u) << (five ? "5" : "6") << " tets per cube";
    EXPECT_EQ(misplaced, 0u) << (five ? "5" : "6") << " tets per cube";
    EXPECT_EQ(claimed, 12u * 12u * 12u) << (five ? "5" : "6") << " tets per cube";
  }
}

TEST(MeshToImageRasterizer, EveryCentreInsideTheGenericModelIsClaimedOnce)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  itk::Point<double, 3> origin;
  origin.Fill(-45.0);
  auto grid =
    Grid({ { 64, 60, 70 } }, itk::Vector<double, 3>(std::array<double, 3>{ 1.4, 1.5, 1.3 }.data()), origin, Oblique());
  const auto   counts = ClaimCounts(source->GetOutput(), grid);
  const auto   truth = BruteForce(source->GetOutput(), grid, 1e-4);
  unsigned int bad = 0;
  for (SizeValueType i = 0; i < counts.size(); ++i)
  {
    bad += counts[i] > 1 || (truth[i] >= 0 && counts[i] != 1) || (truth[i] == -1 && counts[i] != 0);
  }
  EXPECT_EQ(bad, 0u);
}

TEST(MeshToImageRasterizer, StreamedOutputEqualsTheWhole)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  itk::Point<double, 3> origin;
  origin.Fill(-45.0);
  auto reference =
    Grid({ { 60, 64, 50 } }, itk::Vector<double, 3>(std::array<double, 3>{ 1.5, 1.4, 2.0 }.data()), origin, Oblique());
  auto whole = Rasterize(source->GetOutput(), reference);
  for (unsigned int pieces : { 3u, 7u, 16u })
  {
    auto rasterizer = RasterizerType::New();
    rasterizer->SetInput(source->GetOutput());
    rasterizer->SetReferenceImage(reference);
    auto streamer = itk::StreamingImageFilter<IdImageType, IdImageType>::New();
    streamer->SetInput(rasterizer->GetOutput());
    streamer->SetNumberOfStreamDivisions(pieces);
    streamer->Update();
    unsigned int differ = 0;
    for (SizeValueType i = 0; i < reference->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    {
      differ += whole->GetBufferPointer()[i] != streamer->GetOutput()->GetBufferPointer()[i];
    }
    EXPECT_EQ(differ, 0u) << pieces << " pieces";
  }
}

TEST(MeshToImageRasterizer, CoverageIsTheExactIntersectionVolume)
{
  // Per tetrahedron inside an oblique grid: its voxel overlaps sum to its volume. Over a grid that holds the
  // whole model: the coverage image sums to the model's volume, and no voxel exceeds 1.
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  const ModelType *     model = source->GetOutput();
  itk::Point<double, 3> origin;
  origin.Fill(-45.0);
  auto grid =
    Grid({ { 70, 70, 90 } }, itk::Vector<double, 3>(std::array<double, 3>{ 1.3, 1.4, 1.1 }.data()), origin, Oblique());
  const auto   p = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto   tets = model->GetTetrahedra();
  const double voxel = 1.3 * 1.4 * 1.1;
  double       worst = 0.0;
  unsigned int checked = 0;
  for (unsigned int c = 0; c < tets.size(); c += 3)
  {
    std::array<itk::TetrahedronRasterization::Coordinate, 4> v;
    bool                                                     inside = true;
    for (unsigned int k = 0; k < 4; ++k)
    {
      const auto ci = grid->TransformPhysicalPointToContinuousIndex<double>(p[tets[c][k]]);
      v[k] = { ci[0], ci[1], ci[2] };
      for (unsigned int d = 0; d < 3; ++d)
      {
        inside = inside && ci[d] > -0.5 && ci[d] < grid->GetLargestPossibleRegion().GetSize(d) - 0.5;
      }
    }
    if (!inside)
    {
      continue;
    }
    double sum = 0.0;
    itk::TetrahedronRasterization::ForEachVoxelOverlap(itk::TetrahedronRasterization::Prepare(v, tets[c]),
                                                       grid->GetLargestPossibleRegion(),
                                                       [&](const itk::Index<3> &, double w) { sum += w; });
    const double exact = TetrahedronGeometry::SignedVolume(p[tets[c][0]], p[tets[c][1]], p[tets[c][2]], p[tets[c][3]]);
    worst = std::max(worst, std::abs(sum * voxel / exact - 1.0));
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_LT(worst, 1e-9);

  origin[0] = origin[1] = -50.0;
  origin[2] = -70.0;
  IdImageType::DirectionType identity;
  identity.SetIdentity();
  auto covering = Grid({ { 80, 80, 80 } }, itk::Vector<double, 3>(1.3), origin, identity);
  using CoverageType = itk::MeshToImageRasterizer<itk::Image<double, 3>>;
  auto rasterizer = CoverageType::New();
  rasterizer->SetInput(model);
  rasterizer->SetReferenceImage(covering);
  rasterizer->SetOutputMode(CoverageType::OutputModeType::Coverage);
  rasterizer->Update();
  double total = 0.0, maximum = 0.0;
  for (SizeValueType i = 0; i < covering->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    total += rasterizer->GetOutput()->GetBufferPointer()[i];
    maximum = std::max(maximum, rasterizer->GetOutput()->GetBufferPointer()[i]);
  }
  double volume = 0.0;
  for (const auto & t : tets)
  {
    volume += TetrahedronGeometry::SignedVolume(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
  }
  EXPECT_NEAR(total * 1.3 * 1.3 * 1.3 / volume, 1.0, 1e-9);
  EXPECT_LE(maximum, 1.0 + 1e-9);
}

TEST(MeshToImageRasterizer, CoverageOfAShiftedCubeIsAnalytic)
{
  // A 4 mm cube block from 0.25 on a 1 mm grid: voxel k spans [k - 1/2, k + 1/2], so along each axis the
  // fractions are 0.25 (voxel 0), 1 (voxels 1..11), 0.75 (voxel 12); coverage is their product.
  auto                  model = dbm_test::CubeBlock(3, 4.0, false, 0.25);
  itk::Point<double, 3> origin;
  origin.Fill(0.0);
  IdImageType::DirectionType identity;
  identity.SetIdentity();
  using CoverageType = itk::MeshToImageRasterizer<itk::Image<double, 3>>;
  auto rasterizer = CoverageType::New();
  rasterizer->SetInput(model);
  rasterizer->SetSize({ { 16, 16, 16 } });
  rasterizer->SetOrigin(origin);
  rasterizer->SetOutputMode(CoverageType::OutputModeType::Coverage);
  rasterizer->Update();
  const auto fraction = [](long k) { return k == 0 ? 0.25 : (k <= 11 ? 1.0 : (k == 12 ? 0.75 : 0.0)); };
  double     worst = 0.0;
  for (long z = 0; z < 16; ++z)
    for (long y = 0; y < 16; ++y)
      for (long x = 0; x < 16; ++x)
      {
        worst = std::max(
          worst,
          std::abs(rasterizer->GetOutput()->GetPixel({ { x, y, z } }) - fraction(x) * fraction(y) * fraction(z)));
      }
  EXPECT_LT(worst, 1e-12);
}

TEST(MeshToImageRasterizer, PaintsCellValues)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  itk::Point<double, 3> origin;
  origin.Fill(-45.0);
  auto reference = Grid({ { 50, 50, 60 } }, itk::Vector<double, 3>(1.8), origin, Oblique());
  auto ids = Rasterize(source->GetOutput(), reference);
  auto painter = RasterizerType::New();
  painter->SetInput(source->GetOutput());
  painter->SetReferenceImage(reference);
  painter->SetOutputMode(RasterizerType::OutputModeType::CellValue);
  painter->SetCellArrayName("RegionLabel");
  painter->SetOutsideValue(0);
  painter->Update();
  unsigned int wrong = 0, painted = 0;
  for (SizeValueType i = 0; i < reference->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    const int id = ids->GetBufferPointer()[i];
    const int expected = id < 0 ? 0 : source->GetOutput()->GetRegionLabel(id);
    wrong += painter->GetOutput()->GetBufferPointer()[i] != expected;
    painted += id >= 0;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(painted, 1000u);
  painter->SetCellArrayName("NoSuchArray");
  EXPECT_NE(dbm_test::ExceptionText([&] { painter->Update(); }).find("NoSuchArray"), std::string::npos);
}

TEST(MeshToImageRasterizer, MeshOutsideTheGridAndBadInput)
{
  auto                  model = dbm_test::CubeBlock(2, 4.0, false);
  itk::Point<double, 3> origin;
  origin.Fill(100.0);
  IdImageType::DirectionType identity;
  identity.SetIdentity();
  auto far = Grid({ { 8, 8, 8 } }, itk::Vector<double, 3>(1.0), origin, identity);
  auto ids = Rasterize(model, far);
  for (SizeValueType i = 0; i < 512; ++i)
  {
    ASSERT_EQ(ids->GetBufferPointer()[i], -1);
  }
  // Partly outside: the grid covers x in [4, 12): only centres of the mesh's part inside it are claimed.
  origin.Fill(0.0);
  origin[0] = 4.0;
  auto         half = Grid({ { 8, 8, 8 } }, itk::Vector<double, 3>(1.0), origin, identity);
  auto         partial = Rasterize(model, half);
  unsigned int claimed = 0;
  for (SizeValueType i = 0; i < 512; ++i)
  {
    claimed += partial->GetBufferPointer()[i] >= 0;
  }
  EXPECT_EQ(claimed, 4u * 8u * 8u);

  auto inverted = dbm_test::CubeBlock(1, 4.0, false);
  auto tets = inverted->GetTetrahedra();
  std::swap(tets[3][1], tets[3][2]);
  inverted->SetGeometry(itk::TetrahedralMeshTopology::GetPositions(inverted), tets);
  auto rasterizer = RasterizerType::New();
  rasterizer->SetInput(inverted);
  rasterizer->SetReferenceImage(half);
  std::string text = dbm_test::ExceptionText([&] { rasterizer->Update(); });
  EXPECT_NE(text.find("tetrahedron 3"), std::string::npos) << text;
  auto nan = dbm_test::CubeBlock(1, 4.0, false);
  nan->SetPoint(2, itk::Point<double, 3>(std::nan("")));
  rasterizer->SetInput(nan);
  text = dbm_test::ExceptionText([&] { rasterizer->Update(); });
  EXPECT_NE(text.find("non-finite"), std::string::npos) << text;
  rasterizer->SetInput(ModelType::New());
  text = dbm_test::ExceptionText([&] { rasterizer->Update(); });
  EXPECT_NE(text.find("no cells"), std::string::npos) << text;
  auto explicitGrid = RasterizerType::New();
  explicitGrid->SetInput(model);
  explicitGrid->SetSize({ { 4, 4, 4 } });
  RasterizerType::SpacingType spacing;
  spacing.Fill(1.0);
  spacing[2] = 0.0;
  explicitGrid->SetSpacing(spacing);
  text = dbm_test::ExceptionText([&] { explicitGrid->Update(); });
  EXPECT_NE(text.find("spacing along axis 2 is 0"), std::string::npos) << text;
}


TEST(MeshToImageRasterizer, APlainMeshAsInputIsNamed)
{
  auto rasterizer = dbm_test::AnyInput<RasterizerType>::New();
  auto mesh = itk::Mesh<double, 3>::New();
  rasterizer->SetAnyInput(mesh);
  auto grid = IdImageType::New();
  grid->SetRegions(IdImageType::SizeType{ { 4, 4, 4 } });
  rasterizer->SetReferenceImage(grid);
  const auto text = dbm_test::ExceptionText([&] { rasterizer->Update(); });
  EXPECT_NE(text.find("rasterizer's input model is an itk::Mesh, not an itk::BiomechanicalModel"), std::string::npos)
    << text;
}

// The portable 128-bit integer of the exact face predicates, against products known in closed form.
TEST(TetrahedronRasterization, Int128ArithmeticIsExact)
{
  using Int128 = itk::TetrahedronRasterization::Int128;
  const long long big = std::numeric_limits<long long>::max(); // 2^63 - 1
  // (2^63 - 1)^2 = 2^126 - 2^64 + 1: high limb 2^62 - 1, low limb 1.
  const Int128 square = Int128(big) * Int128(big);
  EXPECT_EQ(square.High, (std::uint64_t{ 1 } << 62) - 1);
  EXPECT_EQ(square.Low, 1u);
  EXPECT_EQ(square.Sign(), 1);
  // -(2^63 - 1)^2 is its two's complement; adding the square back gives 0.
  const Int128 negative = Int128(-big) * Int128(big);
  EXPECT_EQ(negative.Sign(), -1);
  EXPECT_EQ((negative + square).Sign(), 0);
  EXPECT_EQ((negative + square).Low, 0u);
  // 2^40 cubed = 2^120 (a three-factor product like the predicates' n . x terms), then minus one.
  const Int128 cube = Int128(1LL << 40) * Int128(1LL << 40) * Int128(1LL << 40);
  EXPECT_EQ(cube.High, std::uint64_t{ 1 } << 56);
  EXPECT_EQ(cube.Low, 0u);
  const Int128 cubeMinusOne = cube - Int128(1);
  EXPECT_EQ(cubeMinusOne.High, (std::uint64_t{ 1 } << 56) - 1);
  EXPECT_EQ(cubeMinusOne.Low, ~std::uint64_t{ 0 });
  // Signs of products of mixed signs, and a difference of equal large products.
  EXPECT_EQ((Int128(-3) * Int128(1LL << 62) * Int128(1LL << 40)).Sign(), -1);
  EXPECT_EQ((Int128(-3) * Int128(-(1LL << 62)) * Int128(1LL << 40)).Sign(), 1);
  const Int128 a = Int128((1LL << 41) + 7) * Int128((1LL << 41) - 5) * Int128(-(1LL << 40) + 3);
  const Int128 b = Int128(-(1LL << 40) + 3) * Int128((1LL << 41) + 7) * Int128((1LL << 41) - 5);
  EXPECT_EQ((a - b).Sign(), 0);
  EXPECT_EQ((a - b + Int128(1)).Sign(), 1);
  EXPECT_EQ((a - b - Int128(1)).Sign(), -1);
}

// The exact inside test is invariant under a translation by whole voxels; an overflow at large coordinates
// (2^23 voxels, near the accepted bound) would break that. Faces pass through centres, so ties are decided.
TEST(TetrahedronRasterization, ExactPredicateIsTranslationInvariantAtLargeCoordinates)
{
  using R = itk::TetrahedronRasterization;
  const std::array<R::Coordinate, 4> base = {
    { { 0.0, 0.0, 0.0 }, { 4.0, 0.0, 0.0 }, { 0.0, 4.0, 0.0 }, { 1.3, 1.7, 4.0 } }
  };
  const std::array<itk::IdentifierType, 4> ids = { { 3, 1, 0, 2 } };
  const double                             shifts[] = { 8388608.0, -8388608.0, 16777200.0 };
  const R::Tetrahedron                     t0 = R::Prepare(base, ids);
  unsigned int                             inside = 0;
  for (const double shift : shifts)
  {
    std::array<R::Coordinate, 4> moved = base;
    for (auto & v : moved)
    {
      v[0] += shift;
      v[1] -= shift / 2;
      v[2] += shift / 4;
    }
    const R::Tetrahedron t1 = R::Prepare(moved, ids);
    const auto           s = static_cast<long long>(shift);
    for (long long k = -1; k <= 5; ++k)
    {
      for (long long j = -1; j <= 5; ++j)
      {
        for (long long i = -1; i <= 5; ++i)
        {
          const bool in = R::ContainsExactly(t0, i, j, k);
          inside += in ? 1 : 0;
          ASSERT_EQ(R::ContainsExactly(t1, i + s, j - s / 2, k + s / 4), in)
            << i << " " << j << " " << k << " " << shift;
        }
      }
    }
  }
  // Centres strictly inside, and on the faces z = 0, y = 0, x = 0 (ties decided by the +i, +j, +k rule).
  EXPECT_GT(inside, 3u * 5u);
}

// Values the output pixel type cannot hold would be truncated or wrapped into other labels: errors instead.
TEST(MeshToImageRasterizer, ValuesThePixelTypeCannotHoldAreErrors)
{
  auto                  model = dbm_test::CubeBlock(2, 4.0, false); // 8 cubes of 6 (or 5) tetrahedra
  itk::Point<double, 3> origin;
  origin.Fill(0.0);
  IdImageType::DirectionType identity;
  identity.SetIdentity();
  auto       reference = Grid({ { 8, 8, 8 } }, itk::Vector<double, 3>(1.0), origin, identity);
  const auto cells = model->GetNumberOfCells();

  auto coverage = itk::MeshToImageRasterizer<itk::Image<int, 3>>::New();
  coverage->SetInput(model);
  coverage->SetReferenceImage(reference);
  coverage->SetOutputMode(itk::MeshToImageRasterizer<itk::Image<int, 3>>::OutputModeType::Coverage);
  std::string text = dbm_test::ExceptionText([&] { coverage->Update(); });
  EXPECT_NE(text.find("needs a floating-point pixel type"), std::string::npos) << text;

  // Ids: a 7-bit type cannot number them all; an unsigned type's default OutsideValue 0 is tetrahedron 0's id.
  auto tiny = itk::MeshToImageRasterizer<itk::Image<signed char, 3>>::New();
  tiny->SetInput(dbm_test::CubeBlock(4, 2.0, false));
  tiny->SetReferenceImage(reference);
  text = dbm_test::ExceptionText([&] { tiny->Update(); });
  EXPECT_NE(text.find("holds ids up to 127"), std::string::npos) << text;
  auto unsignedIds = itk::MeshToImageRasterizer<itk::Image<unsigned short, 3>>::New();
  unsignedIds->SetInput(model);
  unsignedIds->SetReferenceImage(reference);
  text = dbm_test::ExceptionText([&] { unsignedIds->Update(); });
  EXPECT_NE(text.find("OutsideValue 0 is also the id of tetrahedron 0"), std::string::npos) << text;
  unsignedIds->SetOutsideValue(static_cast<unsigned short>(cells)); // one past the last id: fine
  EXPECT_NO_THROW(unsignedIds->Update());
  const auto   signedIds = Rasterize(model, reference);
  unsigned int differ = 0;
  for (SizeValueType i = 0; i < 512; ++i)
  {
    const int id = signedIds->GetBufferPointer()[i];
    differ += unsignedIds->GetOutput()->GetBufferPointer()[i] != (id < 0 ? cells : static_cast<SizeValueType>(id));
  }
  EXPECT_EQ(differ, 0u);

  // Cell values: a fraction into an integer type, and a value beyond the type's range.
  model->AddCellArray("Stiffness", 1, itk::ModelDataArray::ValueKind::Real, 2.0);
  model->GetCellArray("Stiffness")(5, 0) = 2.5;
  auto painter = itk::MeshToImageRasterizer<itk::Image<unsigned char, 3>>::New();
  painter->SetInput(model);
  painter->SetReferenceImage(reference);
  painter->SetOutputMode(itk::MeshToImageRasterizer<itk::Image<unsigned char, 3>>::OutputModeType::CellValue);
  painter->SetCellArrayName("Stiffness");
  text = dbm_test::ExceptionText([&] { painter->Update(); });
  EXPECT_NE(text.find("'Stiffness' holds 2.5 at tetrahedron 5"), std::string::npos) << text;
  model->GetCellArray("Stiffness")(5, 0) = 300.0;
  text = dbm_test::ExceptionText([&] { painter->Update(); });
  EXPECT_NE(text.find("holds 300 at tetrahedron 5, which the output pixel type cannot hold (values 0 to 255"),
            std::string::npos)
    << text;
  model->GetCellArray("Stiffness")(5, 0) = 3.0;
  EXPECT_NO_THROW(painter->Update());
  unsigned int wrong = 0;
  for (SizeValueType i = 0; i < 512; ++i)
  {
    const int id = signedIds->GetBufferPointer()[i];
    wrong += painter->GetOutput()->GetBufferPointer()[i] != (id < 0 ? 0 : (id == 5 ? 3 : 2));
  }
  EXPECT_EQ(wrong, 0u);
}
