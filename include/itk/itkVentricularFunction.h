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
#ifndef itkVentricularFunction_h
#define itkVentricularFunction_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkTetrahedralMeshTopology.h"

#include <array>
#include <vector>

namespace itk
{
/** \class VentricularFunction
 * \brief Global left-ventricular function from a model (Sermesant et al. 2003, section 6): cavity volume,
 * myocardial volume and mass, the long (inertia) axis, and the volume curve's EDV, ESV, SV and EF.
 *
 * The cavity is the solid bounded by the LV endocardial boundary triangles (those whose three vertices carry
 * the EndocardiumLV tag) closed at the base by a fan of triangles from the centroid c of the basal rim (the
 * vertices tagged both EndocardiumLV and Base), as in the paper ("closed by the barycenter of its edge"). The
 * closed surface is exact for the piecewise-linear model, so every quantity below is exact for it:
 * - CavityVolume: the sum of the signed cones from c to the endocardial triangles (the cap's cones are flat).
 * - CavitySectionArea: the area of the cavity's section by a plane (an image slice), from the oriented
 *   intersection segments of the closed surface with the plane; the disc-summation volume of expert
 *   contours (area times slice spacing) is measured with it the same way.
 * - CavityVolumeBelowPlane / CavityVolumeInSlab: the cavity clipped to a half-space or to the slab between
 *   two parallel planes (the imaged part of the cavity): each triangle clipped, cones from a point of the
 *   plane, so the cut face contributes nothing.
 * - ComputeLongAxis: the principal axis of inertia of the cavity solid (largest second moment), through
 *   its centroid and oriented from the apex to the base (towards the rim centroid): the axis along which the
 *   paper measures longitudinal strain.
 *
 * Volumes are in the model's units cubed (mm^3 for mm coordinates); the mass uses MyocardialDensity
 * (1.05 g/mL). Every function throws an itk::ExceptionObject when the model lacks what it needs (no tagged
 * endocardium, no basal rim, a non-unit plane normal, fewer than two frames).
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT VentricularFunction
{
public:
  using PointType = Point<double, 3>;
  using VectorType = Vector<double, 3>;
  using TriangleType = std::array<PointType, 3>;

  /** Density of myocardium, g/mL. */
  static constexpr double MyocardialDensity = 1.05;

  /** The closed cavity surface: endocardial triangles and the basal cap, oriented out of the cavity. */
  static std::vector<TriangleType>
  ClosedCavitySurface(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology);

  /** Centroid of the basal rim of the endocardium. */
  static PointType
  BasalRimCentroid(const BiomechanicalModel * model);

  static double
  CavityVolume(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology);

  /** Sum of the tetrahedra's volumes (the myocardium for an LV model), and its mass in grams for mm
   * coordinates. */
  static double
  MyocardiumVolume(const BiomechanicalModel * model);
  static double
  MyocardialMass(const BiomechanicalModel * model);

  /** Area of the cavity's section by the plane through point with unit normal. */
  static double
  CavitySectionArea(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology, const PointType & point,
                    const VectorType & normal);
  /** The same for an already built closed surface (several planes of one model). */
  static double
  SectionArea(const std::vector<TriangleType> & closedSurface, const PointType & point, const VectorType & normal);

  using SegmentType = std::array<PointType, 2>;
  /** The boundary triangles of the model whose three vertices carry the given SurfaceTag flag, oriented out of
   * the myocardium (e.g. the endocardium or the epicardium, for drawing or distances). */
  static std::vector<TriangleType>
  SurfaceTriangles(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology, SurfaceTagFlag flag);
  /** The intersection of triangles with the plane through point with unit normal: one segment per triangle
   * that crosses it, oriented so that the triangles' outer side is on the right seen from +normal. */
  static std::vector<SegmentType>
  SectionSegments(const std::vector<TriangleType> & triangles, const PointType & point, const VectorType & normal);

  /** Volume of the cavity on the side (x - point) . normal <= 0 of a plane. */
  static double
  CavityVolumeBelowPlane(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology,
                         const PointType & point, const VectorType & normal);
  static double
  VolumeBelowPlane(const std::vector<TriangleType> & closedSurface, const PointType & point, const VectorType & normal);

  /** Volume of the cavity between the planes (x - point) . normal = lower and = upper (lower < upper). */
  static double
  CavityVolumeInSlab(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology,
                     const PointType & point, const VectorType & normal, double lower, double upper);

  struct LongAxis
  {
    PointType  Centre;    // centroid of the cavity
    VectorType Direction; // unit, apex to base
    /** Second moments about the centroid along the three principal axes, ascending (mm^5). */
    std::array<double, 3> PrincipalMoments;
  };
  static LongAxis
  ComputeLongAxis(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology);

  struct VolumeCurveSummary
  {
    double       EndDiastolicVolume{ 0.0 };
    double       EndSystolicVolume{ 0.0 };
    double       StrokeVolume{ 0.0 };
    double       EjectionFraction{ 0.0 }; // fraction, not percent
    unsigned int EndDiastolicFrame{ 0 };  // largest cavity
    unsigned int EndSystolicFrame{ 0 };   // smallest cavity
  };
  /** ED and ES as the largest and smallest volume of the curve; EF = (EDV - ESV) / EDV. */
  static VolumeCurveSummary
  SummarizeVolumeCurve(const std::vector<double> & volumes);
};
} // namespace itk

#endif
