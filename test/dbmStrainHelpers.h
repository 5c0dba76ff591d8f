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
#ifndef dbmStrainHelpers_h
#define dbmStrainHelpers_h

// The phantom's exact strain per AHA segment, in the local frame MyocardialStrainFilter uses: what the strain tests
// of the filter and of the analyzer compare against.

#include "itkBiomechanicalModel.h"
#include "itkCardiacPhantom.h"
#include "itkTensorMassStiffness.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkVentricularFunction.h"

#include <array>
#include <map>

namespace dbm_strain
{
using Vector3 = itk::TensorMassStiffness::Vector3;
using Matrix3 = itk::TensorMassStiffness::Matrix3;

/** Per RegionLabel of the reference model (the start-frame fit), the exact Err, Ecc, Ell at the phase relative to
 * phase 0, in the local frame of the reference's long axis at each tetrahedron's barycentre, volume-weighted: the mean
 * of the phantom's Green-Lagrange strain there, or (averageDeformation, as MyocardialStrainFilter's
 * AverageDeformationGradient) the Green-Lagrange strain of the mean of its deformation gradient there, each in its
 * local frame. */
inline std::map<int, std::array<double, 3>>
ExactSegmentStrain(const itk::BiomechanicalModel * reference, const itk::CardiacPhantom * phantom, double phase,
                   bool averageDeformation)
{
  const itk::TetrahedralMeshTopology topology(reference);
  const auto                         axis = itk::VentricularFunction::ComputeLongAxis(reference, topology);
  const Vector3                      el(axis.Direction[0], axis.Direction[1], axis.Direction[2]);
  const Vector3                      c(axis.Centre[0], axis.Centre[1], axis.Centre[2]);
  struct Sum
  {
    Matrix3 Value{ Matrix3::Zero() }; // of volume x (local strain, or local deformation gradient)
    double  Volume{ 0.0 };
  };
  std::map<int, Sum> sums;
  const auto         tets = reference->GetTetrahedra();
  for (itk::IdentifierType t = 0; t < tets.size(); ++t)
  {
    Vector3 x[4], b = Vector3::Zero();
    for (int k = 0; k < 4; ++k)
    {
      const auto p = reference->GetPoint(tets[t][k]);
      x[k] = Vector3(p[0], p[1], p[2]);
      b += 0.25 * x[k];
    }
    const double volume = std::abs((x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0])) / 6.0;
    Vector3      radial = (b - c) - el * el.dot(b - c);
    if (radial.norm() < 1e-9)
      radial = el.unitOrthogonal(); // as the filter does on the axis
    radial.normalize();
    Matrix3 Q;
    Q.col(0) = radial;
    Q.col(1) = el.cross(radial);
    Q.col(2) = el;
    itk::CardiacPhantom::PointType q;
    for (int i = 0; i < 3; ++i)
      q[i] = b[i];
    const auto exact =
      averageDeformation ? phantom->GetDeformationGradient(q, phase) : phantom->GetGreenLagrangeStrain(q, phase);
    Matrix3 m;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        m(i, j) = exact(i, j);
    auto & s = sums[reference->GetRegionLabel(t)];
    s.Value += volume * (Q.transpose() * m * Q);
    s.Volume += volume;
  }
  std::map<int, std::array<double, 3>> means;
  for (const auto & s : sums)
  {
    Matrix3 E = s.second.Value / s.second.Volume;
    if (averageDeformation)
      E = 0.5 * (E.transpose() * E - Matrix3::Identity());
    means[s.first] = { { E(0, 0), E(1, 1), E(2, 2) } };
  }
  return means;
}
} // namespace dbm_strain

#endif
