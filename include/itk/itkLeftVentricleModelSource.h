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
#ifndef itkLeftVentricleModelSource_h
#define itkLeftVentricleModelSource_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkMeshSource.h"

#include <ostream>

namespace itk
{
/** \class LeftVentricleModelSourceEnums
 * \brief The enumerations of LeftVentricleModelSource, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class LeftVentricleModelSourceEnums
{
public:
  enum class Zoning
  {
    AHA17,
    Levels
  };
  /** How each grid cell is split into tetrahedra: Kuhn (the same split everywhere) or Reflected (the split mirrored
   * in every other circumferential sector). */
  enum class Subdivision
  {
    Kuhn,
    Reflected
  };
};
/** Prints the enumerator as itk::LeftVentricleModelSourceEnums::Zoning::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const LeftVentricleModelSourceEnums::Zoning value);
/** Prints the enumerator as itk::LeftVentricleModelSourceEnums::Subdivision::Name. */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const LeftVentricleModelSourceEnums::Subdivision value);

/** \class LeftVentricleModelSource
 * \brief Generic tetrahedral model of the left-ventricular myocardium on the truncated prolate ellipsoid of
 * Land et al. 2015 (Proc. R. Soc. A 471:20150641), scaled to human size: the "raw model" that Sermesant et
 * al. 2003 (section 2) register and deform to images.
 *
 * Geometry (mm, long axis along +z, apex towards -z): a surface with short radius rs and long radius rl is
 * x = rs sin(theta) cos(phi), y = rs sin(theta) sin(phi), z = -rl cos(theta), theta = 0 at the apex. The wall
 * runs from the endocardium (rs, rl) = (EndocardialShortRadius, EndocardialLongRadius) to the epicardium
 * (EpicardialShortRadius, EpicardialLongRadius), radii varying linearly through the wall; every surface is
 * cut by the flat base plane z = BaseHeight. Defaults: endocardium 25 / 50 mm, epicardium 35 / 60 mm, base at
 * z = 30 mm, so that the cavity holds pi rs^2 [(zb + rl) - (zb^3 + rl^3) / (3 rl^2)] = 117.3 mL (a normal
 * end-diastolic LV volume, 80 mm long) and the myocardium 142.5 mL.
 *
 * Mesh: a structured grid of NumberOfLongitudinalLayers x NumberOfCircumferentialSectors x
 * NumberOfTransmuralLayers cells in (theta, phi, wall depth), each split into six tetrahedra by the Kuhn
 * subdivision (conforming, no hanging nodes, also across the phi = 0 seam); at the apex the theta = 0 nodes of
 * each depth are merged into one and the collapsed tetrahedra dropped. The Kuhn split is chiral: every cell is
 * cut along the same diagonal, so the mesh's stiffness couples radial compression to a twist about the axis
 * (pushing the endocardium 2 mm inwards turns the epicardium by -0.1 degrees), which a fit whose image forces
 * are normal to the walls accumulates over its rest-shape updates: tracking a phantom that does not twist, the
 * Kuhn model turns by -6 degrees at end-systole, the reflected one by 0.4 at most. With Subdivision = Reflected
 * every other sector's split is mirrored in phi: still conforming (a face's diagonal depends only on the other two
 * axes, also across the seam when the number of sectors is odd), with the same cells and tetrahedra, and
 * mirror-symmetric about the planes through the axis at the even sector boundaries (for an even number of
 * sectors), so that no radial load twists it. Defaults 24 x 24 x 3: 2,308 vertices
 * and 10,152 tetrahedra (the paper's size), every tetrahedron positively oriented; with the defaults the
 * smallest dihedral angle is 10.2 degrees and the smallest radius ratio 0.35 (the flat cells next to
 * the apex; the tests bound both).
 *
 * Attributes: cell "RegionLabel", the 17 AHA segments (basal 1-6, mid 7-12, apical 13-16 by thirds of the
 * cavity's long axis, 17 = the apical cap below the cavity tip; segment 1 and 7 centred on +y (anterior),
 * 13 on +y, numbered counterclockwise about +z), or with Zoning = Levels four regions (1 basal, 2 mid,
 * 3 apical, 4 apex); cell "FibreDirection", unit fibre at the tetrahedron's barycentre with the helix angle
 * varying linearly through the wall from EndocardialHelixAngle (+60 deg) to EpicardialHelixAngle (-60 deg),
 * measured in the local tangent plane from the circumferential direction (counterclockwise about +z)
 * towards the base; point "VertexFibreDirection", the same law at the vertices (exactly the set angles on
 * the two surfaces); point "SurfaceTag": EndocardiumLV, Epicardium and Base flags; cell "MaterialId" 0.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT LeftVentricleModelSource : public MeshSource<BiomechanicalModel>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(LeftVentricleModelSource);

  using Self = LeftVentricleModelSource;
  using Superclass = MeshSource<BiomechanicalModel>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(LeftVentricleModelSource, MeshSource);

  using ZoningType = LeftVentricleModelSourceEnums::Zoning;
  using SubdivisionType = LeftVentricleModelSourceEnums::Subdivision;

  itkSetMacro(EndocardialShortRadius, double);
  itkGetConstMacro(EndocardialShortRadius, double);
  itkSetMacro(EndocardialLongRadius, double);
  itkGetConstMacro(EndocardialLongRadius, double);
  itkSetMacro(EpicardialShortRadius, double);
  itkGetConstMacro(EpicardialShortRadius, double);
  itkSetMacro(EpicardialLongRadius, double);
  itkGetConstMacro(EpicardialLongRadius, double);
  itkSetMacro(BaseHeight, double);
  itkGetConstMacro(BaseHeight, double);
  itkSetMacro(NumberOfLongitudinalLayers, unsigned int);
  itkGetConstMacro(NumberOfLongitudinalLayers, unsigned int);
  itkSetMacro(NumberOfCircumferentialSectors, unsigned int);
  itkGetConstMacro(NumberOfCircumferentialSectors, unsigned int);
  itkSetMacro(NumberOfTransmuralLayers, unsigned int);
  itkGetConstMacro(NumberOfTransmuralLayers, unsigned int);
  /** Helix angles in degrees. */
  itkSetMacro(EndocardialHelixAngle, double);
  itkGetConstMacro(EndocardialHelixAngle, double);
  itkSetMacro(EpicardialHelixAngle, double);
  itkGetConstMacro(EpicardialHelixAngle, double);
  itkSetEnumMacro(Zoning, ZoningType);
  itkGetEnumMacro(Zoning, ZoningType);
  /** Kuhn (default) or Reflected; see the class comment. */
  itkSetEnumMacro(Subdivision, SubdivisionType);
  itkGetEnumMacro(Subdivision, SubdivisionType);

  /** Exact volumes (mm^3) of the smooth geometry: the cavity below the base plane, and the wall. */
  double
  GetAnalyticCavityVolume() const;
  double
  GetAnalyticMyocardiumVolume() const;

  /** Volume below the plane z = zb inside the prolate spheroid (rs, rs, rl) centred at the origin. */
  static double
  TruncatedSpheroidVolume(double rs, double rl, double zb);

protected:
  LeftVentricleModelSource() = default;
  ~LeftVentricleModelSource() override = default;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double          m_EndocardialShortRadius{ 25.0 };
  double          m_EndocardialLongRadius{ 50.0 };
  double          m_EpicardialShortRadius{ 35.0 };
  double          m_EpicardialLongRadius{ 60.0 };
  double          m_BaseHeight{ 30.0 };
  unsigned int    m_NumberOfLongitudinalLayers{ 24 };
  unsigned int    m_NumberOfCircumferentialSectors{ 24 };
  unsigned int    m_NumberOfTransmuralLayers{ 3 };
  double          m_EndocardialHelixAngle{ 60.0 };
  double          m_EpicardialHelixAngle{ -60.0 };
  ZoningType      m_Zoning{ ZoningType::AHA17 };
  SubdivisionType m_Subdivision{ SubdivisionType::Kuhn };
};
} // namespace itk

#endif
