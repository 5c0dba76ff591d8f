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

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkBoundaryPointSearch.h"
#include "itkModelAndImageToModelFilter.h"
#include "itkTensorMassStiffness.h"

#include <map>
#include <ostream>

namespace itk
{
/** \class TensorMassDeformableMeshFilterEnums
 * \brief The enumerations of TensorMassDeformableMeshFilter, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class TensorMassDeformableMeshFilterEnums
{
public:
  enum class SolverMode
  {
    Explicit,
    Static
  };
};
/** Prints the enumerator as itk::TensorMassDeformableMeshFilterEnums::SolverMode::Name (as ITK prints its
 * enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const TensorMassDeformableMeshFilterEnums::SolverMode value);

/** \class TensorMassDeformableMeshFilter
 * \brief Local deformation of a biomechanical model in an image (Sermesant et al. 2003, section 3.3): the
 * model evolves under its internal energy, linear elasticity as tensor-mass blocks (TensorMassStiffness,
 * transversely isotropic about the per-tetrahedron fibre), and an external energy from the image.
 *
 * Dynamics: M x'' + C x' + K (x - x0) = F, lumped masses (density Density), damping C = Damping M, explicit
 * (symplectic Euler) time integration with the damping taken implicitly, so that any damping is stable. x0 is the rest
 * shape: the input's positions unless set (SetRestPositions; the tracker uses the previous frame's fit). With
 * Preconditioning (default on) each block row of the system is multiplied by the inverse of its diagonal block, as in
 * section 3.3.1.1, so that the stable time step no longer depends on the Lame constants (it changes how fast the model
 * converges, not where); without it the time step must respect the Courant limit l sqrt(rho / (lambda + 2 mu)) of the
 * stiffest material and shortest edge. TimeStep 0 (default) picks 0.5 of the stable step; a larger one is an
 * error.
 *
 * External force (section 3.3.2): on each surface vertex, along its normal n, proportional to the signed
 * distance d to the boundary point matched by the BoundaryPointSearch: F_v = w d n / (n^T K_vv^-1 n), with
 * w = ExternalWeight times the match's weight and the region's external scale, and K_vv the vertex's stiffness
 * block. The scale 1 / (n^T K_vv^-1 n) is the vertex's stiffness along its normal, so that w is relative to the
 * local stiffness whatever the material, and, preconditioned, the force pulls the vertex towards its match as
 * a spring of stiffness exactly w: the stable step includes it (below), so a large weight cannot make the
 * scheme unstable, also at thin or anisotropic tetrahedra. The search extent shrinks from 1 to
 * FinalExtentScale over the first half of the iterations (coarse to fine). SetExternalForces replaces the
 * image forces by fixed ones (for tests and for the static mode).
 *
 * Materials: a table indexed by the model's MaterialId (default one isotropic material, E = 1, nu = 0.3), the
 * model's FibreDirection per tetrahedron, and per RegionLabel a scale of the internal and external energies.
 * Fixed vertices (SetFixedVertices) keep their rest position.
 *
 * Stops when the mean vertex motion per step, measured as net motion over ConvergenceWindow steps (default 1),
 * falls below ConvergenceTolerance (mm), not within 3 steps of a start from rest, and the largest below
 * MaximumMotionTolerance if set (a few vertices whose match flips between two edges keep moving, so the mean
 * is the robust criterion), or after MaximumNumberOfIterations; VelocityQuench (off by default) restarts from
 * rest a step that moves against the net force; MatchFlipDamping (off by default) slows a vertex whose match
 * keeps jumping from one side of it to the other; IterationEvent after every step, and the loop
 * honours AbortGenerateData. The stable step is 2 / sqrt(lambda_max) of the preconditioned (or mass-scaled)
 * stiffness plus the bound of the external springs; TimeStep 0 (default) takes half of it. It never returns an
 * inverted or non-finite model: the vertices of a tetrahedron that a step would shrink below a tenth of its rest
 * volume (or of its SetCollapseReferencePositions volume) have their step (and velocity) halved, up to 8 times, then
 * are held for that step, while the others move on; this absorbs a wrong match that would crush an element. When more
 * than 5 % of the vertices are held for 50 consecutive steps (the forces crush the mesh), or a value is not finite, it
 * throws, naming the step, the tetrahedron and its volume.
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
class ITK_TEMPLATE_EXPORT TensorMassDeformableMeshFilter : public ModelAndImageToModelFilter<TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TensorMassDeformableMeshFilter);

  using Self = TensorMassDeformableMeshFilter;
  using Superclass = ModelAndImageToModelFilter<TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(TensorMassDeformableMeshFilter, ModelAndImageToModelFilter);

  using ImageType = TImage;
  using ModelType = BiomechanicalModel;
  using SearchType = BoundaryPointSearch<TImage>;
  using Material = TensorMassStiffness::Material;
  using VectorType = Vector<double, 3>;
  /** A force on one vertex (model units: the stiffness's units times mm). */
  using ForceType = VectorType;
  using ForceContainerType = std::vector<ForceType>;

  using SolverModeType = TensorMassDeformableMeshFilterEnums::SolverMode;
  struct RegionScale
  {
    double Internal{ 1.0 };
    double External{ 1.0 };
  };

  itkGetModifiableObjectMacro(BoundarySearch, SearchType);

  /** The filter's own time and that of the objects it owns or was given (the boundary search), so that changing one of
   * them through its accessor re-runs the filter. */
  ModifiedTimeType
  GetMTime() const override;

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
  /** Positions whose tetrahedron volumes set the collapse floor of the backtracking (a tenth of each; default
   * empty: the rest shape, re-measured at each rest-shape update). A tracker whose rest shape is the previous frame
   * passes the start frame's shape, so that the floor does not fall by a tenth at every frame and update. */
  void
  SetCollapseReferencePositions(const std::vector<ModelType::PointType> & reference)
  {
    m_CollapseReferencePositions = reference;
    this->Modified();
  }
  void
  SetFixedVertices(const std::vector<IdentifierType> & vertices)
  {
    m_FixedVertices = vertices;
    this->Modified();
  }
  /** Beyond the paper: a plane that holds the base. The vertices tagged Base (the basal rim and the basal
   * surface) are pulled along the plane's unit normal towards it, as the image forces pull surface vertices
   * towards their matches (the same normal-stiffness scale, weight BasePlaneWeight), so that the model's base
   * stays where the image shows the base (e.g. at the most basal slice that holds LV cavity) even where the
   * slices do not resolve it. */
  void
  SetBasePlane(const ModelType::PointType & point, const Vector<double, 3> & normal);
  void
  RemoveBasePlane()
  {
    m_HasBasePlane = false;
    this->Modified();
  }
  itkGetConstMacro(HasBasePlane, bool);
  itkGetConstReferenceMacro(BasePlanePoint, ModelType::PointType);
  itkGetConstReferenceMacro(BasePlaneNormal, VectorType);
  itkSetMacro(BasePlaneWeight, double);
  itkGetConstMacro(BasePlaneWeight, double);
  /** Beyond the paper: a plane that bounds the cavity at the apex, its unit normal pointing from apex to base. An
   * EndocardiumLV vertex on the apical side of the plane is pulled back to it like a base vertex (weight
   * ApexPlaneWeight); the others are free. Thick slices barely resolve the apex, so that nothing else stops the
   * cavity from growing past the last slice that shows it. */
  void
  SetApexPlane(const ModelType::PointType & point, const Vector<double, 3> & normal);
  void
  RemoveApexPlane()
  {
    m_HasApexPlane = false;
    this->Modified();
  }
  itkGetConstMacro(HasApexPlane, bool);
  itkGetConstReferenceMacro(ApexPlanePoint, ModelType::PointType);
  itkGetConstReferenceMacro(ApexPlaneNormal, VectorType);
  itkSetMacro(ApexPlaneWeight, double);
  itkGetConstMacro(ApexPlaneWeight, double);

  /** Fixed external forces (one per vertex, finite) instead of the image forces; empty to use the image. */
  void
  SetExternalForces(const ForceContainerType & forces)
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
  /** Converged: the mean vertex motion per step (mm) below this, measured over the ConvergenceWindow, in a step
   * that is not among the first 3 after a start from rest (unless the window reaches back before a quench) and that
   * held back at most 5 % of the vertices (default 1e-3). */
  itkSetMacro(ConvergenceTolerance, double);
  itkGetConstMacro(ConvergenceTolerance, double);
  /** Steps over which the mean motion per step is measured for convergence, as net motion (default 1: each
   * step's own motion). Over several steps, vertices that flip between two matches cancel out, so a settled
   * shape in a noisy image converges instead of running to the cap. At least 1. */
  itkSetMacro(ConvergenceWindow, unsigned int);
  itkGetConstMacro(ConvergenceWindow, unsigned int);
  /** Beyond the paper: restart from rest any step whose velocity opposes the net force (the quench of FIRE,
   * Bitzek et al. 2006; default off). With a light Damping it settles the slow, smooth modes, such as the wall
   * sliding along itself, which the normal image forces do not hold, that a heavy damping leaves crawling. */
  itkSetMacro(VelocityQuench, bool);
  itkGetConstMacro(VelocityQuench, bool);
  itkBooleanMacro(VelocityQuench);
  /** Beyond the paper (default off): once the search extent has shrunk to its final scale, a vertex whose match
   * flips, to the other side of the vertex and onto a boundary point farther from the last one than the image's
   * smallest spacing (a pixel), has its mobility (the acceleration its forces give it) halved for the rest of the run:
   * the sign-change rule of Rprop (Riedmiller and Braun 1993), per vertex. On a real heart a vertex between two
   * edges, each of which it only sees from the far side of a switching point (its normal tilts as it moves), runs a
   * limit cycle across that point, 1-2 mm in 8 steps, and keeps a settled shape from converging; halved at each
   * flip, it comes to rest at the switching point, around which the cycle was centred. Statics are unchanged (the
   * mass does not enter them), and a vertex that overshoots a fixed edge does not count (its match stays put). */
  itkSetMacro(MatchFlipDamping, bool);
  itkGetConstMacro(MatchFlipDamping, bool);
  itkBooleanMacro(MatchFlipDamping);
  /** Also required for convergence: the largest vertex motion in a step below this (mm; default 0 = unused). */
  itkSetMacro(MaximumMotionTolerance, double);
  itkGetConstMacro(MaximumMotionTolerance, double);
  /** Beyond the paper: when the fit has converged, reset the rest shape to the fitted shape and continue, this
   * many times (default 0: the paper's fit, elasticity measured from the rest shape throughout). Each update
   * lets the elastic energy regularise the next increment rather than the whole deformation from a generic
   * shape, so the surface closes the remaining gap to the image boundaries (shrinking by the ratio of the
   * smooth modes' stiffness to the external one at every update) while each increment stays smooth. The
   * "Displacement" output stays relative to the original rest shape. */
  itkSetMacro(NumberOfRestShapeUpdates, unsigned int);
  itkGetConstMacro(NumberOfRestShapeUpdates, unsigned int);
  /** Rest-shape updates made by the last run. */
  itkGetConstMacro(RestShapeUpdatesDone, unsigned int);
  /** Steps of the last run that the VelocityQuench restarted from rest. */
  itkGetConstMacro(NumberOfQuenches, unsigned int);
  /** Mobility halvings of the last run (MatchFlipDamping), and the vertices they slowed. */
  itkGetConstMacro(NumberOfMatchFlips, SizeValueType);
  itkGetConstMacro(NumberOfVerticesSlowed, SizeValueType);
  /** Re-run the boundary search every this many steps (default 1); between searches the forces stay as they were. */
  itkSetMacro(SearchInterval, unsigned int);
  itkGetConstMacro(SearchInterval, unsigned int);
  /** Beyond the paper: at a search step, a surface vertex keeps its last match instead of being searched again while
   * the part of its profile the search read (from the vertex to the match) has moved by at most this distance (mm)
   * since it was read, and the match lies within the shrinking extent; the match's distance is then measured again
   * from the vertex along its normal, so the force follows the vertex as a search would. A search finds the nearest
   * edge, so one that moved less than a fraction of the profile step finds the same edge. Near equilibrium the
   * vertices move far less than that per step, and the search is most of a fit's time. A vertex without a match is
   * always searched again, and so is every vertex once the extent is final (from half the cap): the flip damping
   * needs each step's own matches there. A kept match is not exact: measured on the bFFE phantom, a search after the
   * profile moved by d finds the match moved by about 0.3 d along the normal. 0 (default): every vertex is searched at
   * every search step. */
  itkSetMacro(MatchReuseDistance, double);
  itkGetConstMacro(MatchReuseDistance, double);
  /** Surface vertices searched by the last run, summed over its search steps, and the matches kept instead
   * (MatchReuseDistance). */
  itkGetConstMacro(NumberOfVertexSearches, SizeValueType);
  itkGetConstMacro(NumberOfReusedMatches, SizeValueType);

  /** The stable time step of the last run (Courant limit, or 2 / sqrt(max eigenvalue) preconditioned). */
  itkGetConstMacro(StableTimeStep, double);
  /** The paper's Courant estimate l sqrt(rho / (lambda + 2 mu)) of the last run (shortest edge, stiffest
   * material), for comparison with the StableTimeStep of the unpreconditioned scheme. */
  itkGetConstMacro(CourantTimeStep, double);
  itkGetConstMacro(NumberOfIterations, unsigned int);
  /** True when the last run stopped at MaximumNumberOfIterations rather than by convergence. */
  itkGetConstMacro(ReachedIterationLimit, bool);
  /** Steps of the last run that were halved to keep every tetrahedron positive. */
  itkGetConstMacro(NumberOfBacktrackedSteps, unsigned int);
  itkGetConstMacro(LastMaximumMotion, double);
  itkGetConstMacro(LastMeanMotion, double);
  /** Surface vertices matched to an image boundary at the last search, and their mean |signed distance| (mm). */
  itkGetConstMacro(NumberOfMatches, SizeValueType);
  itkGetConstMacro(MeanMatchDistance, double);
  /** External forces applied at the last step (per vertex). */
  const ForceContainerType &
  GetLastExternalForces() const
  {
    return m_LastForces;
  }

protected:
  TensorMassDeformableMeshFilter();
  ~TensorMassDeformableMeshFilter() override = default;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Clone(): a new filter with the same parameters (its boundary search cloned, the same number of work units),
   * without inputs or the results of a run; TemporalMeshTracker's ConcurrentPasses fit with clones. */
  LightObject::Pointer
  InternalClone() const override;

private:
  // The solver's state is Eigen's (the stiffness blocks are 3x3 matrices); the public types are ITK's.
  using Vector3 = TensorMassStiffness::Vector3;
  using Matrix3 = TensorMassStiffness::Matrix3;
  /** What one run works on, built by Prepare and shared by the named steps below. */
  struct Problem
  {
    const TetrahedralMeshTopology *                 Topology{ nullptr }; // the filter's m_Topology
    std::vector<ModelType::TetrahedronConnectivity> Tetrahedra;
    std::vector<Material>                           Materials; // per tetrahedron, region scale applied
    std::vector<Vector3>                            Fibres;    // per tetrahedron, unit or zero
    TensorMassStiffness::Assembly                   K;
    std::vector<Vector3>                            Rest;              // current rest shape
    std::vector<Vector3>                            OriginalRest;      // for the Displacement output
    std::vector<double>                             CollapseReference; // volumes, if a reference shape is set
    std::vector<Vector3>                            X;
    std::vector<char>                               Fixed;
    std::vector<char>                               Base;            // vertices tagged Base
    std::vector<char>                               Endocardium;     // vertices tagged EndocardiumLV
    std::vector<Matrix3>                            InverseDiagonal; // K_vv^-1
    bool                                            ImageForces{ false };
    std::vector<Vector3>                            FixedForces; // the fixed external forces, if given
    typename SearchType::Target                     Search;      // bound when ImageForces
    std::vector<double>                             Mobility;    // per vertex: 1, halved at each flip of its match
    std::vector<typename SearchType::Match>         LastMatches; // of the last search, per surface vertex
    // Per surface vertex: its match before the neighbourhood check (searched, or kept with MatchReuseDistance), and
    // its position and normal when it was last searched.
    std::vector<typename SearchType::Match> Kept;
    std::vector<ModelType::PointType>       SearchedAt;
    std::vector<VectorType>                 SearchedNormal;
  };
  /** Checks the inputs, assembles the stiffness at the rest shape, and sets the start positions. */
  void
  Prepare(const ModelType * input, Problem & problem);
  /** Stiffness blocks and their diagonal inverses at the current rest shape. */
  void
  AssembleAtRest(Problem & problem) const;
  /** External forces at the current positions (fixed ones, or from the boundary search at this iteration); with
   * MatchFlipDamping, the mobility of the vertices whose match flipped is halved. */
  void
  ComputeExternalForces(Problem & problem, unsigned int iteration, std::vector<Vector3> & forces);
  /** Per-vertex inverse "mass" of the explicit scheme: the lumped mass, or preconditioned K_vv^-1. */
  std::vector<Matrix3>
  ComputeInverseMass(const Problem & problem) const;
  /** The stable step of the scheme (and the paper's Courant estimate, for comparison). */
  void
  EstimateStableTimeStep(const Problem & problem, const std::vector<Matrix3> & inverseMass);
  void
  SolveStatic(Problem & problem);
  void
  Integrate(Problem & problem);
  static double
  TetrahedronVolume(const ModelType::TetrahedronConnectivity & t, const std::vector<Vector3> & x)
  {
    return TetrahedronGeometry::SignedVolume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
  }
  void
  StoreLastForces(const std::vector<Vector3> & forces);
  void
  WriteOutput(const ModelType * input, const Problem & problem);

  typename SearchType::Pointer m_BoundarySearch;
  // Of the last input: a tracker fits one connectivity frame after frame, and the topology is rebuilt only when the
  // connectivity changes.
  TetrahedralMeshTopology           m_Topology;
  std::vector<Material>             m_Materials{ Material::Isotropic(1.0, 0.3) };
  std::map<int, RegionScale>        m_RegionScales;
  std::vector<ModelType::PointType> m_RestPositions;
  std::vector<ModelType::PointType> m_CollapseReferencePositions;
  std::vector<IdentifierType>       m_FixedVertices;
  ForceContainerType                m_FixedForces;
  SolverModeType                    m_SolverMode{ SolverModeType::Explicit };
  bool                              m_Preconditioning{ true };
  double                            m_Density{ 1.0 };
  double                            m_Damping{ 0.5 };
  double                            m_TimeStep{ 0.0 };
  double                            m_ExternalWeight{ 0.1 };
  double                            m_FinalExtentScale{ 0.5 };
  unsigned int                      m_MaximumNumberOfIterations{ 500 };
  double                            m_ConvergenceTolerance{ 1e-3 };
  double                            m_MaximumMotionTolerance{ 0.0 };
  unsigned int                      m_ConvergenceWindow{ 1 };
  bool                              m_VelocityQuench{ false };
  bool                              m_MatchFlipDamping{ false };
  unsigned int                      m_SearchInterval{ 1 };
  double                            m_MatchReuseDistance{ 0.0 };
  SizeValueType                     m_NumberOfVertexSearches{ 0 };
  SizeValueType                     m_NumberOfReusedMatches{ 0 };
  bool                              m_HasBasePlane{ false };
  ModelType::PointType              m_BasePlanePoint;
  VectorType                        m_BasePlaneNormal;
  double                            m_BasePlaneWeight{ 1.0 };
  bool                              m_HasApexPlane{ false };
  ModelType::PointType              m_ApexPlanePoint;
  VectorType                        m_ApexPlaneNormal;
  double                            m_ApexPlaneWeight{ 1.0 };
  unsigned int                      m_NumberOfRestShapeUpdates{ 0 };
  unsigned int                      m_RestShapeUpdatesDone{ 0 };
  double                            m_StableTimeStep{ 0.0 };
  double                            m_CourantTimeStep{ 0.0 };
  unsigned int                      m_NumberOfIterations{ 0 };
  bool                              m_ReachedIterationLimit{ false };
  unsigned int                      m_NumberOfBacktrackedSteps{ 0 };
  unsigned int                      m_NumberOfQuenches{ 0 };
  SizeValueType                     m_NumberOfMatchFlips{ 0 };
  SizeValueType                     m_NumberOfVerticesSlowed{ 0 };
  double                            m_LastMaximumMotion{ 0.0 };
  double                            m_LastMeanMotion{ 0.0 };
  SizeValueType                     m_NumberOfMatches{ 0 };
  double                            m_MeanMatchDistance{ 0.0 };
  ForceContainerType                m_LastForces;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTensorMassDeformableMeshFilter.hxx"
#endif

#endif
