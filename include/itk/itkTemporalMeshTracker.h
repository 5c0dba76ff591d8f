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
#ifndef itkTemporalMeshTracker_h
#define itkTemporalMeshTracker_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkImage.h"
#include "itkProcessObject.h"
#include "itkSymmetricAffineICPRegistration.h"
#include "itkTensorMassDeformableMeshFilter.h"

#include <ostream>
#include <vector>

namespace itk
{
/** \class TemporalMeshTrackerEnums
 * \brief The enumerations of TemporalMeshTracker, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class TemporalMeshTrackerEnums
{
public:
  enum class RestShapeMode
  {
    PreviousFrame,
    StartFrame
  };
  enum class Pass
  {
    StartFrameFit,
    Forward,
    Backward
  };
};
/** Prints the enumerator as itk::TemporalMeshTrackerEnums::RestShapeMode::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const TemporalMeshTrackerEnums::RestShapeMode value);
/** Prints the enumerator as itk::TemporalMeshTrackerEnums::Pass::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
                                            operator<<(std::ostream & out, const TemporalMeshTrackerEnums::Pass value);

/** \class TemporalMeshTracker
 * \brief Tracks a biomechanical model through a 4D sequence (Sermesant et al. 2003, section 5): the model
 * fitted to one frame is the rest shape and the starting position of the fit to the next.
 *
 * Inputs: the model (input 0) fitted to the start frame, or the generic model together with an initial
 * transform (SetInitialTransform), in which case the tracker first fits the start frame itself (the
 * Registration's rigid-similarity-affine ICP from that transform, then the DeformableFilter from the registered
 * shape); and "Image", a 4D image (3D + time, time along dimension 3, its spacing the frame interval).
 *
 * Per frame, going round the cycle from StartFrame (default 0, the end-diastolic frame of a cine study):
 * optionally a global stage first (GlobalRegistration, off by default: the paper needs it for breathing
 * motion), then the DeformableFilter with the rest shape given by RestShapeMode: PreviousFrame (the paper:
 * the previous fit) or StartFrame (the start fit, so elasticity measures the deformation from end-diastole).
 * Both stages are owned objects that users configure (boundary criteria, materials, weights) before Update.
 *
 * Beyond the paper (BidirectionalTracking, on by default): a second pass goes backwards from the start frame
 * through the cycle, and each frame's result blends the two passes by distance in time (frame at k steps
 * forward and N - k backward: weight (N - k) / N on the forward fit), so the drift of an N-frame loop does not
 * pile up at the last frames. Either way the CycleClosureError is measured: the mean vertex distance between
 * the forward fit of the last frame (StartFrame - 1) and the fit of that frame tracked directly from the start
 * frame. The two passes are independent once the start frame is fitted, so with ConcurrentPasses (off by default)
 * they run at the same time, the backward one on a second thread, each with a clone of the stages (Clone()) given
 * half their work units: the results are the same bit for bit, and on two cores the tracking takes 45 % less wall
 * time (bench_tracker; CardiacMotionAnalysis on a cine study 23 % less, with its other stages). Events still come from
 * the calling thread only, the backward pass's frames reported as they finish, interleaved with the forward ones;
 * observers of the owned stages see only the start frame's fit.
 *
 * Streaming over time, as StreamingImageFilter does over space: the tracker requests one 3D frame at a time
 * from its upstream (a requested region of size 1 along time) and copies it into a 3D frame, so a reader or
 * source that can stream holds one frame, not the study; the peak is the upstream's frame, the copy, and the
 * models. Outputs: GetOutput(t) for every frame t, the input model's arrays kept and the point array
 * "Displacement" relative to the start frame's fit, so the series composes with BiomechanicalModelSeriesWriter
 * and MyocardialStrainFilter.
 *
 * Observers get an IterationEvent after each frame (GetCurrentFrame, GetCurrentPass) and ProgressEvents; an
 * abort request is honoured between frames (ProcessAborted). A local fit that fails with the base held on the
 * frame's plane at once is tried again with the base brought there in 2, then 4 sub-steps (a plane estimated from
 * thick slices can move by a whole slice between frames; GetFramesFittedInSubSteps); a frame whose fit still
 * fails (divergence, too few matches) is an itk::ExceptionObject that names the frame and carries the stage's
 * message (with the step); no partial result is returned. A frame that is blank (one value throughout) or holds a
 * non-finite value is an error naming it before it is fitted. GetIterationsPerFrame and GetFramesAtIterationCap
 * report convergence.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage4D>
class ITK_TEMPLATE_EXPORT TemporalMeshTracker : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(TemporalMeshTracker);

  using Self = TemporalMeshTracker;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(TemporalMeshTracker, ProcessObject);

  static_assert(TImage4D::ImageDimension == 4, "TemporalMeshTracker needs a 4D (3D + time) image");
  using SequenceType = TImage4D;
  using FrameType = Image<typename TImage4D::PixelType, 3>;
  using ModelType = BiomechanicalModel;
  using RegistrationType = SymmetricAffineICPRegistration<FrameType>;
  using DeformableFilterType = TensorMassDeformableMeshFilter<FrameType>;
  using TransformType = typename RegistrationType::TransformType;
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;

  using RestShapeModeType = TemporalMeshTrackerEnums::RestShapeMode;
  using PassType = TemporalMeshTrackerEnums::Pass;

  using Superclass::SetInput;
  void
  SetInput(const ModelType * model);
  const ModelType *
  GetInput() const;
  itkSetInputMacro(Image, SequenceType);
  itkGetInputMacro(Image, SequenceType);

  /** The fitted model of frame t (0-based, in the image's time order). */
  ModelType *
  GetOutput(unsigned int frame = 0);

  /** Frame at which tracking starts (the frame the input model is fitted to, or is fitted to first). */
  itkSetMacro(StartFrame, unsigned int);
  itkGetConstMacro(StartFrame, unsigned int);
  itkSetEnumMacro(RestShapeMode, RestShapeModeType);
  itkGetEnumMacro(RestShapeMode, RestShapeModeType);
  /** Run the affine ICP before the local fit of every tracked frame (default off). */
  itkSetMacro(GlobalRegistration, bool);
  itkGetConstMacro(GlobalRegistration, bool);
  itkBooleanMacro(GlobalRegistration);
  /** Blend a forward and a backward pass by distance in time (default on). */
  itkSetMacro(BidirectionalTracking, bool);
  itkGetConstMacro(BidirectionalTracking, bool);
  itkBooleanMacro(BidirectionalTracking);
  /** Run the backward pass on a second thread, alongside the forward one (default off; the same results). */
  itkSetMacro(ConcurrentPasses, bool);
  itkGetConstMacro(ConcurrentPasses, bool);
  itkBooleanMacro(ConcurrentPasses);

  /** A plane that holds the model's base, per frame (on both stages: TensorMassDeformableMeshFilter::SetBasePlane
   * and SymmetricAffineICPRegistration::SetBasePlane): e.g.
   * LeftVentricleInitializer's estimate of the basal extent of the cavity in each frame. Empty (default): none;
   * else one per frame. */
  struct Plane
  {
    ModelType::PointType Point;
    Vector<double, 3>    Normal;
  };
  void
  SetBasePlanes(const std::vector<Plane> & planes)
  {
    m_BasePlanes = planes;
    this->Modified();
  }
  const std::vector<Plane> &
  GetBasePlanes() const
  {
    return m_BasePlanes;
  }

  /** Initial pose of a generic input model: set, the tracker registers and fits the start frame first. */
  void
  SetInitialTransform(const TransformType * transform);
  itkGetConstObjectMacro(InitialTransform, TransformType);

  /** The stages, to configure before Update (boundary criteria, materials, weights, iterations). */
  itkGetModifiableObjectMacro(Registration, RegistrationType);
  itkGetModifiableObjectMacro(DeformableFilter, DeformableFilterType);

  /** State for observers of IterationEvent. */
  itkGetConstMacro(CurrentFrame, unsigned int);
  itkGetEnumMacro(CurrentPass, PassType);

  /** Results of the last Update. */
  itkGetConstMacro(CycleClosureError, double);
  /** Deformation steps of each frame's local fit (both passes summed). */
  const std::vector<unsigned int> &
  GetIterationsPerFrame() const
  {
    return m_IterationsPerFrame;
  }
  /** Vertex searches of every local fit (TensorMassDeformableMeshFilter::GetNumberOfVertexSearches, summed over
   * the frames, passes, sub-steps and rest-shape updates): the work the time follows. */
  itkGetConstMacro(NumberOfVertexSearches, SizeValueType);
  /** Frames whose local fit (or the start frame's ICP) stopped at its iteration cap, in the order met. */
  const std::vector<unsigned int> &
  GetFramesAtIterationCap() const
  {
    return m_FramesAtIterationCap;
  }
  /** Frames where the blend of the two passes would have inverted a tetrahedron and the nearer pass was kept. */
  const std::vector<unsigned int> &
  GetFramesNotBlended() const
  {
    return m_FramesNotBlended;
  }
  /** Frames whose local fit failed with the base held on the frame's plane at once and succeeded with the base
   * brought there in sub-steps (2 or 4 fits, each from the last), in the order met. */
  const std::vector<unsigned int> &
  GetFramesFittedInSubSteps() const
  {
    return m_FramesFittedInSubSteps;
  }
  unsigned int
  GetNumberOfFrames() const;

  ModifiedTimeType
  GetMTime() const override;

protected:
  TemporalMeshTracker();
  ~TemporalMeshTracker() override = default;
  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;
  void
  GenerateOutputInformation() override;
  void
  GenerateInputRequestedRegion() override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using ModelPointer = typename ModelType::Pointer;
  using PositionsType = std::vector<ModelType::PointType>;

  /** The stages one pass fits with (the owned ones, or their clones), and what its fits report. */
  struct Stages
  {
    typename RegistrationType::Pointer     Registration;
    typename DeformableFilterType::Pointer DeformableFilter;
    std::vector<unsigned int>              Iterations; // per frame
    std::vector<unsigned int>              FramesAtIterationCap;
    std::vector<unsigned int>              FramesFittedInSubSteps;
    SizeValueType                          VertexSearches{ 0 };
  };
  /** The local fit of a frame from a model and a rest shape; its result, copied. */
  ModelPointer
  Fit(Stages & stages, const ModelType * model, const FrameType * frame, const PositionsType & rest, unsigned int t);
  /** The frame's base plane (if any) on both stages. */
  void
  HoldBase(Stages & stages, unsigned int t) const;
  /** One tracking step: the global stage if on, then the local fit. */
  ModelPointer
  Track(Stages & stages, const ModelType * previous, const PositionsType & startRest, const FrameType * frame,
        unsigned int t);

  typename RegistrationType::Pointer     m_Registration;
  typename DeformableFilterType::Pointer m_DeformableFilter;
  typename TransformType::ConstPointer   m_InitialTransform;
  std::vector<Plane>                     m_BasePlanes;
  unsigned int                           m_StartFrame{ 0 };
  RestShapeModeType                      m_RestShapeMode{ RestShapeModeType::PreviousFrame };
  bool                                   m_GlobalRegistration{ false };
  bool                                   m_BidirectionalTracking{ true };
  bool                                   m_ConcurrentPasses{ false };
  unsigned int                           m_CurrentFrame{ 0 };
  PassType                               m_CurrentPass{ PassType::StartFrameFit };
  double                                 m_CycleClosureError{ 0.0 };
  SizeValueType                          m_NumberOfVertexSearches{ 0 };
  std::vector<unsigned int>              m_IterationsPerFrame;
  std::vector<unsigned int>              m_FramesAtIterationCap;
  std::vector<unsigned int>              m_FramesNotBlended;
  std::vector<unsigned int>              m_FramesFittedInSubSteps;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkTemporalMeshTracker.hxx"
#endif

#endif
