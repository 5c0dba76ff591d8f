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
#ifndef itkMyocardialStrainFilter_h
#define itkMyocardialStrainFilter_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkMeshToMeshFilter.h"
#include "itkTensorMassStiffness.h"
#include "itkVentricularFunction.h"

#include <map>

namespace itk
{
/** \class MyocardialStrainFilter
 * \brief Per-tetrahedron strain and stress of a deformed model relative to a reference configuration of the
 * same mesh (Sermesant et al. 2003, section 6), in the local cardiac frame, with means per anatomical segment.
 *
 * Inputs: the deformed model (input 0, e.g. a TemporalMeshTracker output) and "Reference", the same mesh in the
 * reference configuration (the end-diastolic fit). On linear tetrahedra the displacement gradient is constant
 * per element, so per tetrahedron, exactly:
 * - F = [x1 - x0, x2 - x0, x3 - x0] [X1 - X0, X2 - X0, X3 - X0]^-1 (cell array "DeformationGradient", 9 values
 *   row-major) and the Green-Lagrange strain E = (F^T F - I) / 2 = (grad u + grad u^T + grad u^T grad u) / 2
 *   ("GreenLagrangeStrain");
 * - its components e^T E e along the local cardiac frame of the reference: longitudinal e_l along the LV's
 *   inertia axis (VentricularFunction::ComputeLongAxis of the reference, apex to base), radial e_r from the
 *   axis towards the tetrahedron's barycentre (orthogonal to e_l), circumferential e_c = e_l x e_r
 *   ("RadialStrain", "CircumferentialStrain", "LongitudinalStrain"); along the tetrahedron's FibreDirection
 *   ("FibreStrain", 0 where the fibre is the zero vector); and along a user direction when one is set
 *   ("DirectionalStrain", the paper's eps_v = v^T E v);
 * - the stress of the tensor-mass material law (TensorMassStiffness::Stress: linear, small strain
 *   e = (F + F^T) / 2 - I) with the material of the tetrahedron's MaterialId in the table ("Stress", 9 values,
 *   in the units of the material's moduli) and its fibre component a^T sigma a ("FibreStress").
 *
 * Means: volume-weighted (reference volumes) over each RegionLabel (the AHA segments of an LV model) and over
 * the whole myocardium (GLS, GCS, GRS when multiplied by 100), available after Update. By default the mean of
 * the per-tetrahedron components. With AverageDeformationGradient on, the strain of the mean deformation instead:
 * each tetrahedron's F in its local frame, Q^T F Q with Q = [e_r e_c e_l], averaged over the segment, and the
 * Green-Lagrange strain of that mean (the fibre value: the mean over the tetrahedra of a^T E a, with that strain
 * and each one's fibre). E is quadratic in F, so the mean of the strain also holds half the variance of F. A
 * wall that follows a noisy edge ripples, and then its strain is biased towards stretch even where the
 * segment as a whole contracts. The mean deformation averages the ripples out, because they carry no net
 * motion. Measured on SCD0000201 at ES, the mean-of-strain GCS is +1.9 %, although every mid-ventricular
 * ring of the fit shrinks by 7-13 %. The output is the
 * deformed model with every array kept and the arrays above added. Errors: a reference with another number
 * of vertices or tetrahedra, other connectivity, or an inverted or degenerate reference tetrahedron; a
 * MaterialId outside the table; a reference without a tagged LV endocardium and basal rim.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT MyocardialStrainFilter
  : public MeshToMeshFilter<BiomechanicalModel, BiomechanicalModel>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(MyocardialStrainFilter);

  using Self = MyocardialStrainFilter;
  using Superclass = MeshToMeshFilter<BiomechanicalModel, BiomechanicalModel>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(MyocardialStrainFilter, MeshToMeshFilter);

  using ModelType = BiomechanicalModel;
  using Material = TensorMassStiffness::Material;
  using VectorType = Vector<double, 3>;

  static constexpr const char * DeformationGradientName = "DeformationGradient";
  static constexpr const char * GreenLagrangeStrainName = "GreenLagrangeStrain";
  static constexpr const char * RadialStrainName = "RadialStrain";
  static constexpr const char * CircumferentialStrainName = "CircumferentialStrain";
  static constexpr const char * LongitudinalStrainName = "LongitudinalStrain";
  static constexpr const char * FibreStrainName = "FibreStrain";
  static constexpr const char * DirectionalStrainName = "DirectionalStrain";
  static constexpr const char * StressName = "Stress";
  static constexpr const char * FibreStressName = "FibreStress";

  itkSetInputMacro(Reference, ModelType);
  itkGetInputMacro(Reference, ModelType);

  /** Material table indexed by MaterialId (default: one isotropic material, E = 1, nu = 0.3, as the deformable
   * filter). */
  void
  SetMaterials(const std::vector<Material> & materials);
  const std::vector<Material> &
  GetMaterials() const
  {
    return m_Materials;
  }

  /** A direction (world, normalised when set) along which "DirectionalStrain" is computed; the zero vector
   * (default) computes none. */
  void
  SetDirection(const VectorType & direction);
  itkGetConstMacro(Direction, VectorType);

  /** Segment and global values as the strain of the mean local deformation gradient (on) or the mean of the
   * per-tetrahedron strain (off, the default); the per-tetrahedron arrays are the same either way. */
  itkSetMacro(AverageDeformationGradient, bool);
  itkGetConstMacro(AverageDeformationGradient, bool);
  itkBooleanMacro(AverageDeformationGradient);
  /** Volume-weighted means of the strain components (fractions, not percent). */
  struct StrainMeans
  {
    double        Radial{ 0.0 };
    double        Circumferential{ 0.0 };
    double        Longitudinal{ 0.0 };
    double        Fibre{ 0.0 };
    double        Volume{ 0.0 }; // reference volume of the tetrahedra averaged
    SizeValueType Tetrahedra{ 0 };
  };
  const std::map<int, StrainMeans> &
  GetSegmentMeans() const
  {
    return m_SegmentMeans;
  }
  const StrainMeans &
  GetGlobalMeans() const
  {
    return m_GlobalMeans;
  }
  /** The reference's long axis used for the local frame. */
  const VentricularFunction::LongAxis &
  GetLongAxis() const
  {
    return m_LongAxis;
  }

protected:
  MyocardialStrainFilter();
  ~MyocardialStrainFilter() override = default;
  /** Checks the deformed model's class before MeshSource copies its information (which fails on a plain
   * itk::Mesh with a message that names neither the filter nor the class expected). */
  void
  GenerateOutputInformation() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::vector<Material>         m_Materials{ Material::Isotropic(1.0, 0.3) };
  VectorType                    m_Direction;
  bool                          m_AverageDeformationGradient{ false };
  std::map<int, StrainMeans>    m_SegmentMeans;
  StrainMeans                   m_GlobalMeans;
  VentricularFunction::LongAxis m_LongAxis;
};
} // namespace itk

#endif
