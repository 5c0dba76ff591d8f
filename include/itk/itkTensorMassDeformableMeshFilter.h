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
#ifndef itkTensorMassDeformableMeshFilter_h
#define itkTensorMassDeformableMeshFilter_h

#include "itkBiomechanicalModel.h"
#include "itkBoundaryPointSearch.h"
#include "itkMeshToMeshFilter.h"
#include "itkTensorMassStiffness.h"

#include <map>

namespace itk
{
/** \class TensorMassDeformableMeshFilter
 * \brief Local deformation of a biomechanical model in an image (Sermesant et al. 2003, section 3.3): the
 * model evolves under its internal energy, linear elasticity as tensor-mass blocks (TensorMassStiffness,
 * transversely isotropic about the per-tetrahedron fibre), and an external energy from the image.
 *
 * Dynamics: M x'' + C x' + K (x - x0) = F, lumped masses (density Density), damping C = Damping M, explicit
 * (semi-implicit Euler) time integration. x0 is the rest shape: the input's positions unless set
 * (SetRestPositions; the tracker uses the previous frame's fit). With Preconditioning (default on) each block
 * row of the system is multiplied by the inverse of its diagonal block, as in section 3.3.1.1, so that the
 * stable time step no longer depends on the Lame constants (it changes how fast the model converges, not
 * where); without it the time step must respect the Courant limit l sqrt(rho / (lambda + 2 mu)) of the
 * stiffest material and shortest edge. TimeStep 0 (default) picks 0.5 of the stable step; a larger one is an
 * error.
 *
 * External force (section 3.3.2): on each surface vertex, along its normal, proportional to the distance to
 * the boundary point matched by the BoundaryPointSearch: F_v = ExternalWeight * |K_vv| * s n, with |K_vv|
 * the norm of the vertex's stiffness block (so the weight is relative to the local stiffness) and a per-region
 * external scale; the search extent shrinks from 1 to FinalExtentScale over the iterations (coarse to fine).
 * SetExternalForces replaces the image forces by fixed ones (for tests and for the static mode).
 *
 * Materials: a table indexed by the model's MaterialId (default one isotropic material, E = 1, nu = 0.3), the
 * model's FibreDirection per tetrahedron, and per RegionLabel a scale of the internal and external energies.
 * Fixed vertices (SetFixedVertices) keep their rest position.
 *
 * Stops when the largest vertex motion in a step falls below ConvergenceTolerance (mm), and the mean below
 * MeanConvergenceTolerance if set, or after
 * MaximumNumberOfIterations; IterationEvent after every step. It never returns an inverted or non-finite
 * model: a step that inverts a tetrahedron or produces a non-finite coordinate throws, naming the step, the
 * tetrahedron or vertex and the value.
 *
 * SolverMode Static solves K (x - x0) = F once for the (fixed or initial image) forces with a conjugate
 * gradient, which needs fixed vertices to remove the rigid motions.
 *
 * Inputs: the model (input 0) and the image ("Image"; not needed with fixed external forces). Output: the
 * deformed model, every array kept, plus the point array "Displacement" (x - x0).
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT TensorMassDeformableMeshFilter
  : public MeshToMeshFilter<BiomechanicalModel, BiomechanicalModel>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TensorMassDeformableMeshFilter);

  using Self = TensorMassDeformableMeshFilter;
  using Superclass = MeshToMeshFilter<BiomechanicalModel, BiomechanicalModel>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(TensorMassDeformableMeshFilter, MeshToMeshFilter);

  using ImageType = TImage;
  using ModelType = BiomechanicalModel;
  using SearchType = BoundaryPointSearch<TImage>;
  using Material = TensorMassStiffness::Material;
  using Vector3 = TensorMassStiffness::Vector3;

  enum class SolverModeType
  {
    Explicit,
    Static
  };
  struct RegionScale
  {
    double Internal{ 1.0 };
    double External{ 1.0 };
  };

  itkSetInputMacro(Image, ImageType);
  itkGetInputMacro(Image, ImageType);
  itkGetModifiableObjectMacro(BoundarySearch, SearchType);

  void
  SetMaterials(const std::vector<Material> & materials)
  {
    m_Materials = materials;
    this->Modified();
  }
  const std::vector<Material> &
  GetMaterials() const
  {
    return m_Materials;
  }
  void
  SetRegionScale(int regionLabel, const RegionScale & scale)
  {
    m_RegionScales[regionLabel] = scale;
    this->Modified();
  }
  void
  SetRestPositions(const std::vector<ModelType::PointType> & rest)
  {
    m_RestPositions = rest;
    this->Modified();
  }
  void
  SetFixedVertices(const std::vector<IdentifierType> & vertices)
  {
    m_FixedVertices = vertices;
    this->Modified();
  }
  /** Fixed external forces (one per vertex) instead of the image forces; empty to use the image. */
  void
  SetExternalForces(const std::vector<Vector3> & forces)
  {
    m_FixedForces = forces;
    this->Modified();
  }

  itkSetEnumMacro(SolverMode, SolverModeType);
  itkGetEnumMacro(SolverMode, SolverModeType);
  itkSetMacro(Preconditioning, bool);
  itkGetConstMacro(Preconditioning, bool);
  itkBooleanMacro(Preconditioning);
  itkSetMacro(Density, double);
  itkGetConstMacro(Density, double);
  /** Damping C = Damping * M (per unit time; with preconditioning the time unit is the preconditioned one). */
  itkSetMacro(Damping, double);
  itkGetConstMacro(Damping, double);
  itkSetMacro(TimeStep, double);
  itkGetConstMacro(TimeStep, double);
  itkSetMacro(ExternalWeight, double);
  itkGetConstMacro(ExternalWeight, double);
  itkSetMacro(FinalExtentScale, double);
  itkGetConstMacro(FinalExtentScale, double);
  itkSetMacro(MaximumNumberOfIterations, unsigned int);
  itkGetConstMacro(MaximumNumberOfIterations, unsigned int);
  itkSetMacro(ConvergenceTolerance, double);
  itkGetConstMacro(ConvergenceTolerance, double);
  /** Also required for convergence: the mean vertex motion in a step below this (mm; default 0 = unused). */
  itkSetMacro(MeanConvergenceTolerance, double);
  itkGetConstMacro(MeanConvergenceTolerance, double);
  /** Re-run the boundary search every this many steps (default 1). */
  itkSetMacro(SearchInterval, unsigned int);
  itkGetConstMacro(SearchInterval, unsigned int);

  /** The stable time step of the last run (Courant limit, or 2 / sqrt(max eigenvalue) preconditioned). */
  itkGetConstMacro(StableTimeStep, double);
  /** The paper's Courant estimate l sqrt(rho / (lambda + 2 mu)) of the last run (shortest edge, stiffest
   * material), for comparison with the StableTimeStep of the unpreconditioned scheme. */
  itkGetConstMacro(CourantTimeStep, double);
  itkGetConstMacro(NumberOfIterations, unsigned int);
  itkGetConstMacro(LastMaximumMotion, double);
  /** External forces applied at the last step (per vertex). */
  const std::vector<Vector3> &
  GetLastExternalForces() const
  {
    return m_LastForces;
  }

protected:
  TensorMassDeformableMeshFilter();
  ~TensorMassDeformableMeshFilter() override = default;
  void
  GenerateInputRequestedRegion() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  typename SearchType::Pointer      m_BoundarySearch;
  std::vector<Material>             m_Materials{ Material::Isotropic(1.0, 0.3) };
  std::map<int, RegionScale>        m_RegionScales;
  std::vector<ModelType::PointType> m_RestPositions;
  std::vector<IdentifierType>       m_FixedVertices;
  std::vector<Vector3>              m_FixedForces;
  SolverModeType                    m_SolverMode{ SolverModeType::Explicit };
  bool                              m_Preconditioning{ true };
  double                            m_Density{ 1.0 };
  double                            m_Damping{ 0.5 };
  double                            m_TimeStep{ 0.0 };
  double                            m_ExternalWeight{ 0.1 };
  double                            m_FinalExtentScale{ 0.5 };
  unsigned int                      m_MaximumNumberOfIterations{ 500 };
  double                            m_ConvergenceTolerance{ 1e-3 };
  unsigned int                      m_SearchInterval{ 1 };
  double                            m_StableTimeStep{ 0.0 };
  double                            m_CourantTimeStep{ 0.0 };
  double                            m_MeanConvergenceTolerance{ 0.0 };
  unsigned int                      m_NumberOfIterations{ 0 };
  double                            m_LastMaximumMotion{ 0.0 };
  std::vector<Vector3>              m_LastForces;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTensorMassDeformableMeshFilter.hxx"
#endif

#endif
