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
#include "itkBoundaryPointSearch.h"
#include "itkImageToModelDataFilter.h"
#include "itkModelImageOverlap.h"
#include "itkLeftVentricleModelSource.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"

#include "itkImageRegionIteratorWithIndex.h"
#include "itkShiftScaleImageFilter.h"
#include "itkSymmetricSecondRankTensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using ModelType = itk::BiomechanicalModel;
using itk::TetrahedronGeometry;

ModelType::Pointer
GenericModel()
{
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  ModelType::Pointer model = source->GetOutput();
  return model;
}

// An axis-aligned grid holding the generic model, filled by f(world point).
template <typename TImage, typename F>
typename TImage::Pointer
Fill(double spacing, F && f)
{
  auto                      image = TImage::New();
  typename TImage::SizeType size;
  size.Fill(static_cast<itk::SizeValueType>(std::ceil(110.0 / spacing)));
  image->SetRegions(size);
  typename TImage::SpacingType s;
  s.Fill(spacing);
  image->SetSpacing(s);
  typename TImage::PointType origin;
  origin[0] = origin[1] = -55.0;
  origin[2] = -70.0;
  image->SetOrigin(origin);
  image->Allocate();
  itk::ImageRegionIteratorWithIndex<TImage> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    typename TImage::PointType p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(f(p));
  }
  return image;
}

template <typename TImage>
typename itk::ImageToModelDataFilter<TImage>::Pointer
Assign(const ModelType * model, const TImage * image,
       typename itk::ImageToModelDataFilter<TImage>::StatisticType statistic)
{
  auto filter = itk::ImageToModelDataFilter<TImage>::New();
  filter->SetInput(model);
  filter->SetImage(image);
  filter->SetStatistic(statistic);
  filter->Update();
  return filter;
}

// Voxel centres clearly inside a tetrahedron, by barycentric coordinates (independent of the scanline);
// false when some centre is within 1e-4 of a face (then the rule, not the geometry, decides).
template <typename TImage>
bool
CentresInside(const TImage * image, const std::array<ModelType::PointType, 4> & p, std::vector<itk::Index<3>> & inside)
{
  inside.clear();
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (const auto & q : p)
  {
    const auto c = image->template TransformPhysicalPointToContinuousIndex<double>(q);
    for (unsigned int d = 0; d < 3; ++d)
    {
      lo[d] = std::min(lo[d], c[d]);
      hi[d] = std::max(hi[d], c[d]);
    }
  }
  // Boxes grown by 1e-3 voxel, so that centres on a face (ties) are seen and the tetrahedron skipped.
  for (long k = static_cast<long>(std::ceil(lo[2] - 1e-3)); k <= static_cast<long>(std::floor(hi[2] + 1e-3)); ++k)
    for (long j = static_cast<long>(std::ceil(lo[1] - 1e-3)); j <= static_cast<long>(std::floor(hi[1] + 1e-3)); ++j)
      for (long i = static_cast<long>(std::ceil(lo[0] - 1e-3)); i <= static_cast<long>(std::floor(hi[0] + 1e-3)); ++i)
      {
        itk::Index<3>              idx = { { i, j, k } };
        typename TImage::PointType x;
        image->TransformIndexToPhysicalPoint(idx, x);
        const auto   l = TetrahedronGeometry::BarycentricCoordinates(x, p[0], p[1], p[2], p[3]);
        const double m = std::min({ l[0], l[1], l[2], l[3] });
        if (std::abs(m) < 1e-4)
        {
          return false;
        }
        if (m > 0)
        {
          inside.push_back(idx);
        }
      }
  return true;
}

std::array<ModelType::PointType, 4>
Corners(const ModelType * model, const ModelType::TetrahedronConnectivity & t)
{
  return { model->GetPoint(t[0]), model->GetPoint(t[1]), model->GetPoint(t[2]), model->GetPoint(t[3]) };
}
} // namespace

TEST(ImageToModelDataFilter, MeanCountAndFallbackAgainstBruteForce)
{
  auto model = GenericModel();
  using ImageType = itk::Image<float, 3>;
  using FilterType = itk::ImageToModelDataFilter<ImageType>;
  // A smooth non-linear field, so the mean over a tetrahedron's centres is not its barycentre value.
  const auto f = [](const ImageType::PointType & p) {
    return static_cast<float>(std::sin(0.1 * p[0]) + 0.02 * p[1] * p[2]);
  };
  auto         image = Fill<ImageType>(1.0, f);
  auto         mean = Assign<ImageType>(model, image, FilterType::StatisticType::Mean);
  auto         count = Assign<ImageType>(model, image, FilterType::StatisticType::Count);
  const auto & means = mean->GetOutput()->GetCellArray("ImageMean");
  const auto & counts = count->GetOutput()->GetCellArray("ImageVoxelCount");
  EXPECT_EQ(counts.Kind, itk::ModelDataArray::ValueKind::Integer);
  const auto                 tets = model->GetTetrahedra();
  std::vector<itk::Index<3>> inside;
  unsigned int               checked = 0, fallback = 0;
  for (unsigned int c = 0; c < tets.size(); ++c)
  {
    const auto p = Corners(model, tets[c]);
    if (!CentresInside(image.GetPointer(), p, inside))
    {
      continue;
    }
    EXPECT_EQ(counts(c), inside.size()) << "tetrahedron " << c;
    if (inside.empty())
    {
      // Fallback: trilinear at the barycentre (checked against ITK's own interpolation of the same image).
      ImageType::PointType centre;
      centre.Fill(0.0);
      for (const auto & q : p)
        for (unsigned int d = 0; d < 3; ++d)
          centre[d] += 0.25 * q[d];
      const auto ci = image->TransformPhysicalPointToContinuousIndex<double>(centre);
      double     expected = 0.0;
      const long b[3] = { static_cast<long>(std::floor(ci[0])),
                          static_cast<long>(std::floor(ci[1])),
                          static_cast<long>(std::floor(ci[2])) };
      for (unsigned int corner = 0; corner < 8; ++corner)
      {
        double        w = 1.0;
        itk::Index<3> idx;
        for (unsigned int d = 0; d < 3; ++d)
        {
          const bool up = (corner >> d) & 1;
          w *= up ? ci[d] - b[d] : 1.0 - (ci[d] - b[d]);
          idx[d] = b[d] + up;
        }
        expected += w * image->GetPixel(idx);
      }
      EXPECT_NEAR(means(c), expected, 1e-6) << "tetrahedron " << c;
      ++fallback;
      continue;
    }
    double expected = 0.0;
    for (const auto & idx : inside)
    {
      expected += image->GetPixel(idx);
    }
    EXPECT_NEAR(means(c), expected / inside.size(), 1e-5) << "tetrahedron " << c;
    ++checked;
  }
  EXPECT_GT(checked, 5000u);
  EXPECT_GT(fallback, 10u);
}

TEST(ImageToModelDataFilter, MajorityAndMedianRecoverKnownLabels)
{
  auto model = GenericModel();
  using LabelImageType = itk::Image<unsigned char, 3>;
  using FilterType = itk::ImageToModelDataFilter<LabelImageType>;
  // Label slabs of 9 mm along z: a tetrahedron whose four vertices share a slab lies in it (slabs are convex).
  const auto label = [](const LabelImageType::PointType & p) {
    return static_cast<unsigned char>(1 + std::floor((p[2] + 70.0) / 9.0));
  };
  auto         image = Fill<LabelImageType>(0.8, label);
  auto         majority = Assign<LabelImageType>(model, image, FilterType::StatisticType::MajorityLabel);
  auto         median = Assign<LabelImageType>(model, image, FilterType::StatisticType::Median);
  const auto & votes = majority->GetOutput()->GetCellArray("ImageMajorityLabel");
  const auto & medians = median->GetOutput()->GetCellArray("ImageMedian");
  const auto   tets = model->GetTetrahedra();
  unsigned int checked = 0;
  for (unsigned int c = 0; c < tets.size(); ++c)
  {
    const auto p = Corners(model, tets[c]);
    const auto l = label(p[0]);
    if (label(p[1]) == l && label(p[2]) == l && label(p[3]) == l)
    {
      EXPECT_EQ(votes(c), l) << "tetrahedron " << c;
      EXPECT_EQ(medians(c), l) << "tetrahedron " << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000u);
  // The assignment keeps the model's own arrays.
  EXPECT_TRUE(majority->GetOutput()->HasCellArray("RegionLabel"));
}

TEST(ImageToModelDataFilter, SignInvariantFibreDirectionsFromVectorsAndTensors)
{
  auto model = GenericModel();
  // Per 10 mm slab along x a known direction; voxel vectors flip sign at random (DTI directions are
  // sign-free), tensors are lambda1 a a^T + lambda2 (I - a a^T).
  const auto direction = [](const itk::Point<double, 3> & p) {
    const double           angle = 0.4 * std::floor((p[0] + 60.0) / 10.0);
    itk::Vector<double, 3> a;
    a[0] = std::cos(angle) * 0.8;
    a[1] = std::sin(angle) * 0.8;
    a[2] = 0.6;
    return a;
  };
  std::mt19937 rng(11);
  using VectorImageType = itk::Image<itk::Vector<float, 3>, 3>;
  auto vectors = Fill<VectorImageType>(1.2, [&](const VectorImageType::PointType & p) {
    const auto            a = direction(p);
    const float           sign = (rng() & 1) ? 1.0f : -1.0f;
    itk::Vector<float, 3> v;
    for (unsigned int d = 0; d < 3; ++d)
      v[d] = sign * static_cast<float>(a[d]);
    return v;
  });
  using TensorImageType = itk::Image<itk::SymmetricSecondRankTensor<double, 3>, 3>;
  auto tensors = Fill<TensorImageType>(1.2, [&](const TensorImageType::PointType & p) {
    const auto                                a = direction(p);
    itk::SymmetricSecondRankTensor<double, 3> t;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        t(i, j) = 1.7e-3 * a[i] * a[j] + 0.4e-3 * ((i == j ? 1.0 : 0.0) - a[i] * a[j]);
    return t;
  });
  auto fromVectors = Assign<VectorImageType>(
    model, vectors, itk::ImageToModelDataFilter<VectorImageType>::StatisticType::PrincipalDirection);
  auto fromTensors = Assign<TensorImageType>(
    model, tensors, itk::ImageToModelDataFilter<TensorImageType>::StatisticType::PrincipalDirection);
  const auto & fv = fromVectors->GetOutput()->GetCellArray("FibreDirection");
  const auto & ft = fromTensors->GetOutput()->GetCellArray("FibreDirection");
  const auto   tets = model->GetTetrahedra();
  unsigned int checked = 0;
  for (unsigned int c = 0; c < tets.size(); ++c)
  {
    // Tetrahedra in one slab with a voxel to spare, so that interpolation neighbours share the direction.
    const auto p = Corners(model, tets[c]);
    const auto a = direction(p[0]);
    bool       oneSlab = true;
    for (auto q : p)
    {
      for (const double dx : { -1.3, 1.3 })
      {
        auto shifted = q;
        shifted[0] += dx;
        oneSlab = oneSlab && direction(shifted) == a;
      }
    }
    if (!oneSlab)
    {
      continue;
    }
    double dv = 0.0, dt = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      dv += fv(c, d) * a[d];
      dt += ft(c, d) * a[d];
    }
    EXPECT_NEAR(std::abs(dv), 1.0, 1e-6) << "tetrahedron " << c;
    EXPECT_NEAR(std::abs(dt), 1.0, 1e-9) << "tetrahedron " << c;
    ++checked;
  }
  EXPECT_GT(checked, 2000u);
}

TEST(ImageToModelDataFilter, VolumeWeightedMeanOfAConstantFieldIsExact)
{
  // Volume-weighted statistics use every voxel a tetrahedron overlaps, weighted by the exact shared volume
  // (whose exactness the rasterizer tests check); a constant image must come back exactly, also for the
  // tetrahedra that contain no voxel centre.
  auto model = GenericModel();
  using ImageType = itk::Image<double, 3>;
  using FilterType = itk::ImageToModelDataFilter<ImageType>;
  auto image = Fill<ImageType>(1.0, [](const ImageType::PointType &) { return 1.0; });
  auto filter = FilterType::New();
  filter->SetInput(model);
  filter->SetImage(image);
  filter->SetStatistic(FilterType::StatisticType::Mean);
  filter->VolumeWeightedOn();
  filter->Update();
  const auto & means = filter->GetOutput()->GetCellArray("ImageMean");
  for (unsigned int c = 0; c < model->GetNumberOfCells(); ++c)
  {
    ASSERT_NEAR(means(c), 1.0, 1e-12) << "tetrahedron " << c; // a constant image gives its value exactly
  }
}

TEST(ImageToModelDataFilter, VertexSamplingIsExactForLinearFields)
{
  auto model = GenericModel();
  using ImageType = itk::Image<double, 3>;
  using FilterType = itk::ImageToModelDataFilter<ImageType>;
  const auto   f = [](const ImageType::PointType & p) { return 3.0 + 0.5 * p[0] - 0.25 * p[1] + 0.125 * p[2]; };
  auto         image = Fill<ImageType>(1.3, f);
  auto         linear = Assign<ImageType>(model, image, FilterType::StatisticType::VertexLinear);
  auto         nearest = Assign<ImageType>(model, image, FilterType::StatisticType::VertexNearest);
  const auto & lv = linear->GetOutput()->GetPointArray("ImageValue");
  const auto & nv = nearest->GetOutput()->GetPointArray("ImageValue");
  for (unsigned int v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto p = model->GetPoint(v);
    EXPECT_NEAR(lv(v), f(p), 1e-9) << "vertex " << v;
    // Nearest voxel: the field at the rounded index.
    const auto    ci = image->TransformPhysicalPointToContinuousIndex<double>(p);
    itk::Index<3> idx;
    for (unsigned int d = 0; d < 3; ++d)
      idx[d] = static_cast<long>(std::floor(ci[d] + 0.5));
    EXPECT_EQ(nv(v), image->GetPixel(idx)) << "vertex " << v;
  }
}

TEST(ImageToModelDataFilter, BadInputGivesClearErrors)
{
  auto model = GenericModel();
  using VectorImageType = itk::Image<itk::Vector<float, 2>, 3>;
  using FilterType = itk::ImageToModelDataFilter<VectorImageType>;
  auto image =
    Fill<VectorImageType>(5.0, [](const VectorImageType::PointType &) { return itk::Vector<float, 2>(1.0f); });
  auto filter = FilterType::New();
  filter->SetInput(model);
  filter->SetImage(image);
  filter->SetStatistic(FilterType::StatisticType::Median);
  EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find("scalar image; this one has 2"), std::string::npos);
  filter->SetStatistic(FilterType::StatisticType::PrincipalDirection);
  EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find("has 2 components"), std::string::npos);
  auto empty = VectorImageType::New();
  filter->SetImage(empty);
  filter->SetStatistic(FilterType::StatisticType::Mean);
  EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find("empty"), std::string::npos);
  filter->SetImage(image);
  filter->SetInput(ModelType::New());
  EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find("no cells"), std::string::npos);
}

// The base of the model + image stages: however small a region of the image was requested before (by a
// streamed consumer), the stage asks its upstream for the whole image, and reads the same values as from the
// image itself; without an image, ITK's required-input error.
TEST(ModelAndImageToModelFilter, RequestsTheWholeImageFromAStreamingUpstream)
{
  using ImageType = itk::Image<float, 3>;
  using FilterType = itk::ImageToModelDataFilter<ImageType>;
  auto model = GenericModel();
  auto image = Fill<ImageType>(2.0, [](const ImageType::PointType & x) { return static_cast<float>(x[0] + 2 * x[2]); });
  auto upstream = itk::ShiftScaleImageFilter<ImageType, ImageType>::New(); // streams: produces what is requested
  upstream->SetInput(image);
  upstream->SetShift(1.0);
  auto       small = image->GetLargestPossibleRegion();
  const auto largest = small;
  small.SetSize(0, 3);
  upstream->GetOutput()->SetRequestedRegion(small);
  auto filter = FilterType::New();
  filter->SetInput(model);
  filter->SetImage(upstream->GetOutput());
  filter->SetStatistic(FilterType::StatisticType::VertexLinear);
  filter->Update();
  EXPECT_EQ(upstream->GetOutput()->GetBufferedRegion(), largest);
  EXPECT_EQ(image->GetBufferedRegion(), largest);
  auto shifted =
    Fill<ImageType>(2.0, [](const ImageType::PointType & x) { return static_cast<float>(x[0] + 2 * x[2] + 1); });
  const auto   direct = Assign<ImageType>(model, shifted, FilterType::StatisticType::VertexLinear);
  const auto & a = filter->GetOutput()->GetPointArray("ImageValue").Values;
  const auto & b = direct->GetOutput()->GetPointArray("ImageValue").Values;
  ASSERT_EQ(a.size(), model->GetNumberOfPoints());
  EXPECT_EQ(a, b);
  auto noImage = FilterType::New();
  noImage->SetInput(model);
  const auto text = dbm_test::ExceptionText([&] { noImage->Update(); });
  EXPECT_NE(text.find("Input Image is required but not set"), std::string::npos) << text;
}

// The overlap bound is exact: a voxel counts from its centre minus half a spacing, so an image whose first
// centre is half a voxel plus 0.01 mm beyond the model's largest x misses it, and minus 0.01 mm meets it.
TEST(ModelImageOverlap, AModelOutsideTheImageOrAnAllNaNImageIsAnError)
{
  using ImageType = itk::Image<float, 3>;
  auto   model = GenericModel();
  double maxX = -1e300;
  for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
  {
    maxX = std::max(maxX, it.Value()[0]);
  }
  auto image = Fill<ImageType>(5.0, [](const ImageType::PointType &) { return 100.0f; });
  EXPECT_NO_THROW(itk::ModelImageOverlap::Check(model.GetPointer(), image.GetPointer(), "test"));
  auto origin = image->GetOrigin();
  origin[0] = maxX + 2.5 - 0.01;
  image->SetOrigin(origin);
  EXPECT_NO_THROW(itk::ModelImageOverlap::Check(model.GetPointer(), image.GetPointer(), "test"));
  origin[0] = maxX + 2.5 + 0.01;
  image->SetOrigin(origin);
  const std::string text =
    dbm_test::ExceptionText([&] { itk::ModelImageOverlap::Check(model.GetPointer(), image.GetPointer(), "test"); });
  EXPECT_NE(text.find("test: the model"), std::string::npos) << text;
  EXPECT_NE(text.find("lies entirely outside the image"), std::string::npos) << text;

  // The stages that read the image at the model refuse it: the sampler and the boundary search.
  using FilterType = itk::ImageToModelDataFilter<ImageType>;
  auto filter = FilterType::New();
  filter->SetInput(model);
  filter->SetImage(image);
  EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find("lies entirely outside"), std::string::npos);
  auto                               search = itk::BoundaryPointSearch<ImageType>::New();
  const itk::TetrahedralMeshTopology topology(model->GetTetrahedra(), model->GetNumberOfPoints());
  const auto                         target = search->Bind(image, model, topology);
  std::vector<itk::BoundaryPointSearch<ImageType>::PointType>  positions(model->GetNumberOfPoints());
  std::vector<itk::BoundaryPointSearch<ImageType>::VectorType> normals(model->GetNumberOfPoints());
  for (unsigned int v = 0; v < positions.size(); ++v)
  {
    positions[v] = model->GetPoint(v);
    normals[v].Fill(0.0);
    normals[v][0] = 1.0;
  }
  EXPECT_NE(dbm_test::ExceptionText([&] { search->Search(target, positions, normals); }).find("lies entirely outside"),
            std::string::npos);
  // Moved into the image (as an initial transform does), the same model searches.
  for (auto & p : positions)
  {
    p[0] += 5.0;
  }
  EXPECT_NO_THROW(search->Search(target, positions, normals));

  // An image of NaN only; one finite pixel is enough to search.
  auto nan = Fill<ImageType>(5.0, [](const ImageType::PointType &) { return std::nanf(""); });
  EXPECT_NE(
    dbm_test::ExceptionText([&] { search->Bind(nan, model, topology); }).find("no finite value (all 10648 pixels"),
    std::string::npos);
  filter->SetImage(nan);
  EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find("no finite value"), std::string::npos);
  ImageType::IndexType corner;
  corner.Fill(0);
  nan->SetPixel(corner, 1.0f);
  EXPECT_NO_THROW(search->Bind(nan, model, topology));
}
