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
#ifndef itkSymmetricAffineICPRegistration_h
#define itkSymmetricAffineICPRegistration_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkAffineTransform.h"
#include "itkBiomechanicalModel.h"
#include "itkBoundaryPointSearch.h"
#include "itkDataObjectDecorator.h"
#include "itkModelAndImageToModelFilter.h"
#include "itkPointSetTransformEstimation.h"
#include "itkProcessObject.h"

#include <ostream>

namespace itk
{
/** \class SymmetricAffineICPRegistrationEnums
 * \brief The enumerations of SymmetricAffineICPRegistration, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class SymmetricAffineICPRegistrationEnums
{
public:
  enum class Stage
  {
    Rigid = 0,
    Similarity = 1,
    Affine = 2
  };
};
/** Prints the enumerator as itk::SymmetricAffineICPRegistrationEnums::Stage::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const SymmetricAffineICPRegistrationEnums::Stage value);

/** \class SymmetricAffineICPRegistration
 * \brief Global registration of a model to an image (Sermesant et al. 2003, section 3.2): an Iterative Closest
 * Point loop in which each surface vertex is matched to the boundary point found along its normal
 * (BoundaryPointSearch, section 3.1) and the transform re-estimated from the matches, first rigid, then
 * similarity, then affine, each stage to convergence.
 *
 * The estimator is the paper's symmetric criterion (Criterion Symmetric, default) or plain least squares
 * (LeastSquares), so both can be compared on the same data (see PointSetTransformEstimation): with noisy
 * matches least squares shrinks the model and can collapse it to a singular transform, the symmetric
 * criterion does not. The rigid stage is the same for both.
 *
 * Each iteration transforms the input model's vertices by the current transform, recomputes the outward
 * normals, searches the image, and estimates the transform that maps the model's own vertices onto their
 * matches. A stage converges when no vertex moves more than ConvergenceTolerance (mm) between iterations, or
 * after MaximumIterationsPerStage; the boundary search extent is scaled by StageExtentScale for each stage
 * (coarse to fine). The initial transform (default identity) is settable, and ComputeAxisAlignment gives the
 * rigid transform that puts the model's centroid and long axis on a given point and axis (the paper's initial
 * superimposition of image and model axes). Observers get an IterationEvent and a ProgressEvent (by the iteration
 * budget) after every iteration; AbortGenerateData stops the loop with a ProcessAborted that says where.
 *
 * Inputs: the model (input 0), the image ("Image") and optionally the initial transform ("InitialTransform", a
 * decorated transform). Outputs: the transformed model (output 0, all
 * arrays kept) and the AffineTransform (GetTransformOutput, a decorated output). Errors (itk::ExceptionObject,
 * with the stage and iteration): no image, a model with no surface or bad tetrahedra, too few matches,
 * degenerate matches (collinear, non-unique or singular estimate), a transform that inverts the model.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT SymmetricAffineICPRegistration : public ModelAndImageToModelFilter<TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SymmetricAffineICPRegistration);

  using Self = SymmetricAffineICPRegistration;
  using Superclass = ModelAndImageToModelFilter<TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(SymmetricAffineICPRegistration, ModelAndImageToModelFilter);

  using ImageType = TImage;
  using ModelType = BiomechanicalModel;
  using TransformType = AffineTransform<double, 3>;
  using DecoratedTransformType = DataObjectDecorator<TransformType>;
  using SearchType = BoundaryPointSearch<TImage>;
  using CriterionType = PointSetTransformEstimation::CriterionType;
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;

  using StageType = SymmetricAffineICPRegistrationEnums::Stage;


  /** Output 0 (GetOutput()) is the moved model; output 1 the transform found, model to image. */
  const DecoratedTransformType *
  GetTransformOutput() const;
  const TransformType *
  GetTransform() const
  {
    return this->GetTransformOutput()->Get();
  }

  /** The boundary search: set its surface parameters for the image's modality. */
  itkGetModifiableObjectMacro(BoundarySearch, SearchType);

  /** The filter's own time and that of the boundary search it owns, so that changing the search through its
   * accessor re-runs the filter. */
  ModifiedTimeType
  GetMTime() const override;

  itkSetEnumMacro(Criterion, CriterionType);
  itkGetEnumMacro(Criterion, CriterionType);
  /** The last stage run (Rigid: rigid only; Similarity: rigid then similarity; Affine: all three). */
  itkSetEnumMacro(FinalStage, StageType);
  itkGetEnumMacro(FinalStage, StageType);
  itkSetMacro(MaximumIterationsPerStage, unsigned int);
  itkGetConstMacro(MaximumIterationsPerStage, unsigned int);
  itkSetMacro(ConvergenceTolerance, double);
  itkGetConstMacro(ConvergenceTolerance, double);
  void
  SetStageExtentScale(StageType stage, double scale)
  {
    m_StageExtentScale[static_cast<unsigned int>(stage)] = scale;
    this->Modified();
  }

  /** Beyond the paper: a plane that holds the model's base. Each Base-tagged vertex is matched to its projection
   * on the plane (weight BasePlaneWeight, like an image match), so that the global transform keeps the basal rim
   * where the image shows the base instead of letting it drift where the base vertices see nothing. */
  void
  SetBasePlane(const Point<double, 3> & point, const Vector<double, 3> & normal);
  void
  RemoveBasePlane()
  {
    m_HasBasePlane = false;
    this->Modified();
  }
  itkGetConstMacro(HasBasePlane, bool);
  itkSetMacro(BasePlaneWeight, double);
  itkGetConstMacro(BasePlaneWeight, double);
  /** Beyond the paper: a plane that bounds the cavity at the apex, its normal pointing from apex to base. An
   * EndocardiumLV vertex that the transform puts on the apical side of the plane is matched to its projection on
   * it (weight ApexPlaneWeight); the others are free. Across thick slices the image barely resolves the apex
   * (its through-plane matches weigh little) while the in-plane ones, where the generic apex is narrower than the
   * real one, pull it outwards: an affine stage answers by stretching the cavity beyond the last slice with
   * cavity, which this bound prevents. */
  void
  SetApexPlane(const Point<double, 3> & point, const Vector<double, 3> & normal);
  void
  RemoveApexPlane()
  {
    m_HasApexPlane = false;
    this->Modified();
  }
  itkGetConstMacro(HasApexPlane, bool);
  itkSetMacro(ApexPlaneWeight, double);
  itkGetConstMacro(ApexPlaneWeight, double);
  /** True when a stage of the last run stopped at MaximumIterationsPerStage rather than by convergence. */
  itkGetConstMacro(ReachedIterationLimit, bool);

  /** The model's start pose (optional; the identity when not set): a named, decorated input "InitialTransform",
   * so that a change of the transform's parameters re-runs the registration through the pipeline. */
  itkSetGetDecoratedObjectInputMacro(InitialTransform, TransformType);

  /** State for observers of IterationEvent. */
  itkGetConstMacro(CurrentStage, StageType);
  itkGetConstMacro(CurrentIteration, unsigned int);
  /** Matches found and their mean |signed distance| (mm) at the last iteration. */
  itkGetConstMacro(NumberOfMatches, SizeValueType);
  itkGetConstMacro(MeanMatchDistance, double);
  itkGetConstMacro(TotalIterations, unsigned int);

  /** Rigid transform putting the model's vertex centroid on centre and its long axis (principal axis of its
   * vertices, oriented from apex to base by the base-tagged vertices when there are some) on axis. */
  static typename TransformType::Pointer
  ComputeAxisAlignment(const ModelType * model, const Point<double, 3> & centre, const Vector<double, 3> & axis);

protected:
  SymmetricAffineICPRegistration();
  ~SymmetricAffineICPRegistration() override = default;
  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Clone(): a new registration with the same parameters (its boundary search cloned, the same number of work
   * units), without inputs (the initial transform included) or the results of a run. */
  LightObject::Pointer
  InternalClone() const override;

private:
  typename SearchType::Pointer m_BoundarySearch;
  CriterionType                m_Criterion{ CriterionType::Symmetric };
  StageType                    m_FinalStage{ StageType::Affine };
  unsigned int                 m_MaximumIterationsPerStage{ 50 };
  double                       m_ConvergenceTolerance{ 0.05 };
  std::array<double, 3>        m_StageExtentScale{ { 1.0, 0.8, 0.6 } };
  StageType                    m_CurrentStage{ StageType::Rigid };
  unsigned int                 m_CurrentIteration{ 0 };
  unsigned int                 m_TotalIterations{ 0 };
  SizeValueType                m_NumberOfMatches{ 0 };
  double                       m_MeanMatchDistance{ 0.0 };
  bool                         m_HasBasePlane{ false };
  Point<double, 3>             m_BasePlanePoint;
  Vector<double, 3>            m_BasePlaneNormal;
  double                       m_BasePlaneWeight{ 1.0 };
  bool                         m_HasApexPlane{ false };
  Point<double, 3>             m_ApexPlanePoint;
  Vector<double, 3>            m_ApexPlaneNormal;
  double                       m_ApexPlaneWeight{ 1.0 };
  bool                         m_ReachedIterationLimit{ false };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSymmetricAffineICPRegistration.hxx"
#endif

#endif
