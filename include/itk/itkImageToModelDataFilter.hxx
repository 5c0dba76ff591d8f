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
#ifndef itkImageToModelDataFilter_hxx
#define itkImageToModelDataFilter_hxx

#include "itkImageToModelDataFilter.h"
#include "itkModelImageOverlap.h"

#include "itkDefaultConvertPixelTraits.h"
#include "itkMultiThreaderBase.h"
#include "itkTetrahedronRasterization.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Eigenvalues)

#include <algorithm>
#include <cmath>
#include <map>

namespace itk
{
template <typename TImage>
ImageToModelDataFilter<TImage>::ImageToModelDataFilter() = default;

template <typename TImage>
std::string
ImageToModelDataFilter<TImage>::GetEffectiveOutputArrayName() const
{
  if (!m_OutputArrayName.empty())
  {
    return m_OutputArrayName;
  }
  switch (m_Statistic)
  {
    case StatisticType::Mean:
      return "ImageMean";
    case StatisticType::Median:
      return "ImageMedian";
    case StatisticType::MajorityLabel:
      return "ImageMajorityLabel";
    case StatisticType::Count:
      return "ImageVoxelCount";
    case StatisticType::PrincipalDirection:
      return BiomechanicalModel::FibreDirectionName;
    default:
      return "ImageValue";
  }
}

template <typename TImage>
unsigned int
ImageToModelDataFilter<TImage>::NumberOfComponents() const
{
  return DefaultConvertPixelTraits<PixelType>::GetNumberOfComponents();
}

template <typename TImage>
template <typename TVisitor>
void
ImageToModelDataFilter<TImage>::ForEachInterpolationSample(const ContinuousIndex<double, 3> & index, bool nearest,
                                                           TVisitor && visit) const
{
  // Clamped to the image, so that points outside take the nearest voxel on its border.
  const auto region = this->GetImage()->GetBufferedRegion();
  double     c[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    const double lo = static_cast<double>(region.GetIndex(d));
    const double hi = lo + static_cast<double>(region.GetSize(d)) - 1.0;
    c[d] = std::min(hi, std::max(lo, index[d]));
  }
  if (nearest)
  {
    Index<3> idx;
    for (unsigned int d = 0; d < 3; ++d)
    {
      idx[d] = static_cast<IndexValueType>(std::floor(c[d] + 0.5));
    }
    visit(idx, 1.0);
    return;
  }
  IndexValueType base[3];
  double         frac[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    base[d] = static_cast<IndexValueType>(std::floor(c[d]));
    frac[d] = c[d] - static_cast<double>(base[d]);
  }
  for (unsigned int corner = 0; corner < 8; ++corner)
  {
    double   w = 1.0;
    Index<3> idx;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const bool up = (corner >> d) & 1;
      w *= up ? frac[d] : 1.0 - frac[d];
      idx[d] = std::min<IndexValueType>(base[d] + (up ? 1 : 0),
                                        region.GetIndex(d) + static_cast<IndexValueType>(region.GetSize(d)) - 1);
    }
    if (w > 0.0)
    {
      visit(idx, w);
    }
  }
}

namespace ImageToModelDataFilterDetail
{
// Unit principal eigenvector of a symmetric 3x3 matrix, its largest component made positive.
inline std::array<double, 3>
PrincipalDirection(const Eigen::Matrix3d & m)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m);
  Eigen::Vector3d                                v = solver.eigenvectors().col(2); // eigenvalues ascend
  Eigen::Index                                   largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  if (v[largest] < 0.0)
  {
    v = -v;
  }
  return { v[0], v[1], v[2] };
}

// The symmetric matrix that a pixel of n components contributes: v v^T (n = 3) or the tensor (n = 6, 9).
inline Eigen::Matrix3d
AsMatrix(const double * c, unsigned int n)
{
  Eigen::Matrix3d m;
  if (n == 3)
  {
    Eigen::Vector3d v(c[0], c[1], c[2]);
    m = v * v.transpose();
  }
  else if (n == 6)
  {
    // SymmetricSecondRankTensor order: xx, xy, xz, yy, yz, zz.
    m << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  }
  else
  {
    m << c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8];
    m = 0.5 * (m + m.transpose()).eval();
  }
  return m;
}
} // namespace ImageToModelDataFilterDetail

template <typename TImage>
void
ImageToModelDataFilter<TImage>::GenerateData()
{
  using namespace ImageToModelDataFilterDetail;
  const ModelType * input = this->GetInput();
  const ImageType * image = this->GetImage();
  ModelType *       output = this->GetOutput();
  if (input == nullptr || image == nullptr)
  {
    itkExceptionMacro("both a model (input 0) and an image are needed");
  }
  const auto region = image->GetBufferedRegion();
  if (region.GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("the image is empty (size " << region.GetSize() << ")");
  }
  if (input->GetNumberOfCells() == 0)
  {
    itkExceptionMacro("the model has no cells");
  }
  // Outside the image every tetrahedron would quote the nearest border voxel.
  ModelImageOverlap::Check(input, image, this->GetNameOfClass());
  ModelImageOverlap::CheckFinite(image, this->GetNameOfClass());
  const auto         tets = input->GetCheckedTetrahedra();
  const unsigned int n = this->NumberOfComponents();
  const bool         scalarOnly = m_Statistic == StatisticType::Median || m_Statistic == StatisticType::MajorityLabel;
  if (scalarOnly && n != 1)
  {
    itkExceptionMacro("Median and MajorityLabel need a scalar image; this one has " << n << " components");
  }
  if (m_Statistic == StatisticType::PrincipalDirection && n != 3 && n != 6 && n != 9)
  {
    itkExceptionMacro("PrincipalDirection needs vectors (3 components) or tensors (6 or 9); this image has "
                      << n << " components");
  }
  output->Graft(input);
  output->SetBufferedRegionToLargestPossibleRegion();
  const std::string name = this->GetEffectiveOutputArrayName();
  const auto        toIndex = [image](const ModelType::PointType & p) {
    return image->template TransformPhysicalPointToContinuousIndex<double>(p);
  };

  if (m_Statistic == StatisticType::VertexLinear || m_Statistic == StatisticType::VertexNearest)
  {
    ModelDataArray array;
    array.Name = name;
    array.NumberOfComponents = n;
    array.Kind = ModelDataArray::ValueKind::Real;
    array.Values.resize(input->GetNumberOfPoints() * n);
    for (auto it = input->GetPoints()->Begin(); it != input->GetPoints()->End(); ++it)
    {
      double * out = &array.Values[it.Index() * n];
      this->ForEachInterpolationSample(
        toIndex(it.Value()), m_Statistic == StatisticType::VertexNearest, [&](const Index<3> & idx, double w) {
          const PixelType & p = image->GetPixel(idx);
          for (unsigned int k = 0; k < n; ++k)
          {
            out[k] +=
              w * static_cast<double>(DefaultConvertPixelTraits<PixelType>::GetNthComponent(static_cast<int>(k), p));
          }
        });
    }
    output->SetPointArray(array);
    return;
  }

  const unsigned int outComponents =
    m_Statistic == StatisticType::PrincipalDirection ? 3 : (scalarOnly || m_Statistic == StatisticType::Count ? 1 : n);
  ModelDataArray array;
  array.Name = name;
  array.NumberOfComponents = outComponents;
  array.Kind = (m_Statistic == StatisticType::MajorityLabel || m_Statistic == StatisticType::Count)
                 ? ModelDataArray::ValueKind::Integer
                 : ModelDataArray::ValueKind::Real;
  array.Values.assign(tets.size() * outComponents, 0.0);

  const auto positions = [input]() {
    std::vector<ModelType::PointType> p(input->GetNumberOfPoints());
    for (auto it = input->GetPoints()->Begin(); it != input->GetPoints()->End(); ++it)
    {
      p.at(it.Index()) = it.Value();
    }
    return p;
  }();

  const auto processTet = [&](SizeValueType c) {
    std::array<TetrahedronRasterization::Coordinate, 4> v;
    ModelType::PointType                                centre;
    centre.Fill(0.0);
    for (unsigned int k = 0; k < 4; ++k)
    {
      const auto ci = toIndex(positions[tets[c][k]]);
      v[k] = { ci[0], ci[1], ci[2] };
      for (unsigned int d = 0; d < 3; ++d)
      {
        centre[d] += 0.25 * positions[tets[c][k]][d];
      }
    }
    const auto tet = TetrahedronRasterization::Prepare(v, tets[c]);
    // Samples: components and weight.
    std::vector<double> values;
    std::vector<double> weights;
    const auto          add = [&](const Index<3> & idx, double w) {
      const PixelType & p = image->GetPixel(idx);
      for (unsigned int k = 0; k < n; ++k)
      {
        values.push_back(
          static_cast<double>(DefaultConvertPixelTraits<PixelType>::GetNthComponent(static_cast<int>(k), p)));
      }
      weights.push_back(w);
    };
    if (m_VolumeWeighted && m_Statistic != StatisticType::Count)
    {
      TetrahedronRasterization::ForEachVoxelOverlap(tet, region, add);
    }
    else
    {
      TetrahedronRasterization::ForEachVoxelCentre(tet, region, [&add](const Index<3> & idx) { add(idx, 1.0); });
    }
    double * out = &array.Values[c * outComponents];
    if (m_Statistic == StatisticType::Count)
    {
      out[0] = static_cast<double>(weights.size());
      return;
    }
    if (weights.empty())
    {
      // Fallback at the barycentre: the nearest voxel for the order statistics (a value the image holds),
      // the eight trilinear neighbours with their weights for the means (so that for directions the outer
      // products are interpolated, which keeps the result sign-invariant).
      this->ForEachInterpolationSample(toIndex(centre), scalarOnly, add);
    }
    switch (m_Statistic)
    {
      case StatisticType::Mean: {
        double total = 0.0;
        for (SizeValueType s = 0; s < weights.size(); ++s)
        {
          total += weights[s];
          for (unsigned int k = 0; k < n; ++k)
          {
            out[k] += weights[s] * values[s * n + k];
          }
        }
        for (unsigned int k = 0; k < n; ++k)
        {
          out[k] /= total;
        }
        break;
      }
      case StatisticType::Median: {
        std::vector<SizeValueType> order(weights.size());
        for (SizeValueType s = 0; s < order.size(); ++s)
        {
          order[s] = s;
        }
        std::sort(
          order.begin(), order.end(), [&values](SizeValueType a, SizeValueType b) { return values[a] < values[b]; });
        double total = 0.0;
        for (const double w : weights)
        {
          total += w;
        }
        double cumulative = 0.0;
        for (const SizeValueType s : order)
        {
          cumulative += weights[s];
          if (cumulative >= 0.5 * total)
          {
            out[0] = values[s];
            break;
          }
        }
        break;
      }
      case StatisticType::MajorityLabel: {
        std::map<double, double> votes; // ordered: ties go to the smallest label
        for (SizeValueType s = 0; s < weights.size(); ++s)
        {
          votes[values[s]] += weights[s];
        }
        double best = -1.0;
        for (const auto & vote : votes)
        {
          if (vote.second > best)
          {
            best = vote.second;
            out[0] = vote.first;
          }
        }
        break;
      }
      case StatisticType::PrincipalDirection: {
        Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
        for (SizeValueType s = 0; s < weights.size(); ++s)
        {
          sum += weights[s] * AsMatrix(&values[s * n], n);
        }
        const auto d = PrincipalDirection(sum);
        std::copy(d.begin(), d.end(), out);
        break;
      }
      default:
        break;
    }
  };
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(0, tets.size(), processTet, nullptr);
  output->SetCellArray(array);
}

template <typename TImage>
void
ImageToModelDataFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Statistic: " << m_Statistic << std::endl;
  os << indent << "VolumeWeighted: " << m_VolumeWeighted << std::endl;
  os << indent << "OutputArrayName: " << this->GetEffectiveOutputArrayName() << std::endl;
}
} // namespace itk

#endif
