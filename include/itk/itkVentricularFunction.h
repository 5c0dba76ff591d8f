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

#include "itkBiomechanicalModel.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"

namespace itk
{
/** \class VentricularFunction
 * \brief Global function from a model (Sermesant et al. 2003, section 6): the LV cavity volume enclosed by the
 * endocardial surface, closed at the base by the centroid of its basal rim.
 *
 * The cavity is the union of the cones from the rim centroid c to the endocardial boundary triangles (those
 * whose three vertices carry the EndocardiumLV tag). The cap that closes the base is a fan of triangles
 * around c; when the rim is planar its cones are flat, and in general they are included exactly by the
 * divergence theorem since every cone shares the apex c.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class VentricularFunction
{
public:
  /** Cavity volume (mm^3 for mm coordinates); throws if the model has no tagged endocardium or basal rim. */
  static double
  CavityVolume(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology)
  {
    const auto                    p = TetrahedralMeshTopology::GetPositions(model);
    const int                     endo = static_cast<int>(SurfaceTagFlag::EndocardiumLV);
    const int                     base = static_cast<int>(SurfaceTagFlag::Base);
    BiomechanicalModel::PointType c;
    c.Fill(0.0);
    unsigned int rim = 0;
    for (IdentifierType v = 0; v < p.size(); ++v)
    {
      const int tag = model->GetSurfaceTag(v);
      if ((tag & endo) && (tag & base))
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          c[d] += p[v][d];
        }
        ++rim;
      }
    }
    if (rim == 0)
    {
      itkGenericExceptionMacro("cavity volume: the model has no vertex tagged both EndocardiumLV and Base");
    }
    for (unsigned int d = 0; d < 3; ++d)
    {
      c[d] /= rim;
    }
    double       volume = 0.0;
    unsigned int triangles = 0;
    for (const auto & tri : topology.GetBoundaryTriangles())
    {
      if ((model->GetSurfaceTag(tri[0]) & endo) && (model->GetSurfaceTag(tri[1]) & endo) &&
          (model->GetSurfaceTag(tri[2]) & endo))
      {
        // The triangle faces out of the myocardium, into the cavity: its cone counts negatively.
        volume -= TetrahedronGeometry::SignedVolume(c, p[tri[0]], p[tri[1]], p[tri[2]]);
        ++triangles;
      }
    }
    if (triangles == 0)
    {
      itkGenericExceptionMacro("cavity volume: the model has no endocardial boundary triangle");
    }
    return volume;
  }
};
} // namespace itk

#endif
