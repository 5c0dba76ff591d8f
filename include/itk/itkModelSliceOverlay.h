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
#ifndef itkModelSliceOverlay_h
#define itkModelSliceOverlay_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkImage.h"
#include "itkRGBPixel.h"

namespace itk
{
/** \class ModelSliceOverlay
 * \brief One image slice with the fitted model's endocardial (red) and epicardial (green) contours drawn on
 * it: the figures of Sermesant et al. 2003 (section 5.3, figures 13-15) with which a fit is judged.
 *
 * The contours are the exact intersections of the model's LV-endocardial and epicardial boundary triangles
 * with the slice's plane (VentricularFunction::SectionSegments), drawn in the slice's pixel grid magnified
 * Zoom times. The grey levels are windowed to the 1st-99th percentiles of the slice (robust to a few bright
 * voxels). An empty intersection draws nothing (a slice beyond the apex or the base).
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT ModelSliceOverlay
{
public:
  using FrameType = Image<float, 3>;
  using RGBPixelType = RGBPixel<unsigned char>;
  using OverlayImageType = Image<RGBPixelType, 2>;

  static constexpr unsigned char EndocardiumColour[3] = { 255, 40, 40 };
  static constexpr unsigned char EpicardiumColour[3] = { 40, 255, 40 };

  /** Slice `slice` (index along the frame's third axis) of the frame, magnified zoom times (1-16), with the
   * contours of the model. The output's spacing and origin are those of the magnified slice in its plane. */
  static OverlayImageType::Pointer
  Render(const FrameType * frame, unsigned int slice, const BiomechanicalModel * model, unsigned int zoom = 2);
};
} // namespace itk

#endif
