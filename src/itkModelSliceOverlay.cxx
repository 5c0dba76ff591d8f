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
#include "itkModelSliceOverlay.h"

#include "itkImageRegionConstIterator.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkVentricularFunction.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace itk
{
constexpr unsigned char ModelSliceOverlay::EndocardiumColour[3];
constexpr unsigned char ModelSliceOverlay::EpicardiumColour[3];

auto
ModelSliceOverlay::Render(const FrameType * frame, unsigned int slice, const BiomechanicalModel * model,
                          unsigned int zoom) -> OverlayImageType::Pointer
{
  if (frame == nullptr || model == nullptr)
  {
    itkGenericExceptionMacro("ModelSliceOverlay: no " << (frame ? "model" : "image"));
  }
  const auto region = frame->GetBufferedRegion();
  if (slice >= region.GetSize(2) || region.GetSize(0) == 0 || region.GetSize(1) == 0)
  {
    itkGenericExceptionMacro("ModelSliceOverlay: slice " << slice << " outside the image's " << region.GetSize(2)
                                                         << " slices");
  }
  if (zoom < 1 || zoom > 16)
  {
    itkGenericExceptionMacro("ModelSliceOverlay: zoom " << zoom << " outside 1-16");
  }
  const unsigned int nx = static_cast<unsigned int>(region.GetSize(0));
  const unsigned int ny = static_cast<unsigned int>(region.GetSize(1));
  const auto         first = region.GetIndex();

  // Grey window from the slice's 1st and 99th percentiles.
  std::vector<float> values;
  values.reserve(static_cast<size_t>(nx) * ny);
  FrameType::IndexType index = first;
  index[2] += slice;
  for (unsigned int y = 0; y < ny; ++y)
  {
    for (unsigned int x = 0; x < nx; ++x)
    {
      index[0] = first[0] + x;
      index[1] = first[1] + y;
      const float v = frame->GetPixel(index);
      if (std::isfinite(v))
      {
        values.push_back(v);
      }
    }
  }
  double low = 0.0, high = 1.0;
  if (!values.empty())
  {
    const auto at = [&values](double q) {
      auto nth = values.begin() + static_cast<std::ptrdiff_t>(q * (values.size() - 1));
      std::nth_element(values.begin(), nth, values.end());
      return static_cast<double>(*nth);
    };
    low = at(0.01);
    high = at(0.99);
  }
  if (!(high > low))
  {
    high = low + 1.0;
  }

  auto                          output = OverlayImageType::New();
  OverlayImageType::SizeType    size = { { nx * zoom, ny * zoom } };
  OverlayImageType::SpacingType spacing;
  spacing[0] = frame->GetSpacing()[0] / zoom;
  spacing[1] = frame->GetSpacing()[1] / zoom;
  output->SetRegions(size);
  output->SetSpacing(spacing);
  output->Allocate();
  for (unsigned int y = 0; y < ny * zoom; ++y)
  {
    for (unsigned int x = 0; x < nx * zoom; ++x)
    {
      index[0] = first[0] + x / zoom;
      index[1] = first[1] + y / zoom;
      const double v = frame->GetPixel(index);
      const double g = std::isfinite(v) ? std::min(1.0, std::max(0.0, (v - low) / (high - low))) : 0.0;
      RGBPixelType pixel;
      pixel.Fill(static_cast<unsigned char>(std::lround(255.0 * g)));
      output->SetPixel({ { x, y } }, pixel);
    }
  }

  // The slice's plane: through the centre of its first voxel, normal along the third axis of the grid.
  ContinuousIndex<double, 3> centre;
  for (unsigned int i = 0; i < 3; ++i)
  {
    centre[i] = first[i];
  }
  centre[2] += slice;
  VentricularFunction::PointType point;
  frame->TransformContinuousIndexToPhysicalPoint(centre, point);
  VentricularFunction::VectorType normal;
  for (unsigned int i = 0; i < 3; ++i)
  {
    normal[i] = frame->GetDirection()(i, 2);
  }
  normal.Normalize();

  const TetrahedralMeshTopology topology(model);
  const auto                    draw = [&](SurfaceTagFlag flag, const unsigned char colour[3]) {
    const auto segments =
      VentricularFunction::SectionSegments(VentricularFunction::SurfaceTriangles(model, topology, flag), point, normal);
    for (const auto & s : segments)
    {
      ContinuousIndex<double, 3> a, b;
      frame->TransformPhysicalPointToContinuousIndex(s[0], a);
      frame->TransformPhysicalPointToContinuousIndex(s[1], b);
      // Magnified pixel coordinates (pixel centres at (i + 0.5) / zoom - 0.5 in slice pixels).
      const double ax = (a[0] - first[0] + 0.5) * zoom - 0.5, ay = (a[1] - first[1] + 0.5) * zoom - 0.5;
      const double bx = (b[0] - first[0] + 0.5) * zoom - 0.5, by = (b[1] - first[1] + 0.5) * zoom - 0.5;
      const double length = std::hypot(bx - ax, by - ay);
      const int    steps = std::max(1, static_cast<int>(std::ceil(2.0 * length)));
      for (int k = 0; k <= steps; ++k)
      {
        const double w = static_cast<double>(k) / steps;
        const long   x = std::lround(ax + w * (bx - ax));
        const long   y = std::lround(ay + w * (by - ay));
        if (x >= 0 && y >= 0 && x < static_cast<long>(nx * zoom) && y < static_cast<long>(ny * zoom))
        {
          RGBPixelType pixel;
          pixel.Set(colour[0], colour[1], colour[2]);
          output->SetPixel({ { x, y } }, pixel);
        }
      }
    }
  };
  draw(SurfaceTagFlag::Epicardium, EpicardiumColour);
  draw(SurfaceTagFlag::EndocardiumLV, EndocardiumColour);
  return output;
}
} // namespace itk
