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
#ifndef itkTemporalMeshTracker_hxx
#define itkTemporalMeshTracker_hxx

#include "itkTemporalMeshTracker.h"

#include "itkSequenceFrameExtractor.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace itk
{
template <typename TImage4D>
TemporalMeshTracker<TImage4D>::TemporalMeshTracker()
  : m_Registration(RegistrationType::New())
  , m_DeformableFilter(DeformableFilterType::New())
{
  this->SetNumberOfRequiredInputs(1);
  this->AddRequiredInputName("Image");
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
  // Myocardium is nearly incompressible: with nu = 0.45 the circumferential shortening of systole thickens the
  // wall, as in the heart, instead of shrinking the myocardium's volume.
  m_DeformableFilter->SetMaterials({ DeformableFilterType::Material::Isotropic(1.0, 0.45) });
}

template <typename TImage4D>
DataObject::Pointer
TemporalMeshTracker<TImage4D>::MakeOutput(DataObjectPointerArraySizeType)
{
  return ModelType::New().GetPointer();
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::SetInput(const ModelType * model)
{
  this->ProcessObject::SetNthInput(0, const_cast<ModelType *>(model));
}

template <typename TImage4D>
auto
TemporalMeshTracker<TImage4D>::GetInput() const -> const ModelType *
{
  return ModelType::FromInput(this->ProcessObject::GetInput(0), "tracker's input model");
}

template <typename TImage4D>
auto
TemporalMeshTracker<TImage4D>::GetOutput(unsigned int frame) -> ModelType *
{
  // Outputs exist before the number of frames is known, so that a downstream filter can be connected first;
  // GenerateOutputInformation rejects one beyond the sequence.
  const auto count = this->GetNumberOfIndexedOutputs();
  if (frame >= count)
  {
    this->SetNumberOfIndexedOutputs(frame + 1);
    for (DataObjectPointerArraySizeType i = count; i <= frame; ++i)
    {
      this->SetNthOutput(i, this->MakeOutput(i));
    }
  }
  return static_cast<ModelType *>(this->ProcessObject::GetOutput(frame));
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::SetInitialTransform(const TransformType * transform)
{
  m_InitialTransform = transform;
  this->Modified();
}

template <typename TImage4D>
unsigned int
TemporalMeshTracker<TImage4D>::GetNumberOfFrames() const
{
  const SequenceType * image = this->GetImage();
  return image ? static_cast<unsigned int>(image->GetLargestPossibleRegion().GetSize(3)) : 0u;
}

template <typename TImage4D>
ModifiedTimeType
TemporalMeshTracker<TImage4D>::GetMTime() const
{
  // The owned stages (whose times include their boundary searches) and the initial transform are parameters of
  // this filter.
  ModifiedTimeType t = std::max({ Superclass::GetMTime(), m_Registration->GetMTime(), m_DeformableFilter->GetMTime() });
  if (m_InitialTransform)
  {
    t = std::max(t, m_InitialTransform->GetMTime());
  }
  return t;
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::GenerateOutputInformation()
{
  const SequenceType * image = this->GetImage();
  const ModelType *    input = this->GetInput();
  if (image == nullptr || input == nullptr)
  {
    itkExceptionMacro("a model (input 0) and a 4D image are needed");
  }
  const unsigned int frames = this->GetNumberOfFrames();
  if (frames == 0)
  {
    itkExceptionMacro("the 4D image has no frame (size " << image->GetLargestPossibleRegion().GetSize() << ")");
  }
  if (m_StartFrame >= frames)
  {
    itkExceptionMacro("start frame " << m_StartFrame << " is beyond the sequence's " << frames << " frames");
  }
  if (!m_BasePlanes.empty() && m_BasePlanes.size() != frames)
  {
    itkExceptionMacro(<< m_BasePlanes.size() << " base planes given for a sequence of " << frames << " frames");
  }
  if (this->GetNumberOfIndexedOutputs() > frames)
  {
    itkExceptionMacro("output " << this->GetNumberOfIndexedOutputs() - 1 << " was requested but the sequence has "
                                << frames << " frames");
  }
  (void)this->GetOutput(frames - 1);
  for (unsigned int t = 0; t < frames; ++t)
  {
    this->GetOutput(t)->CopyInformation(input);
  }
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion(); // the model: all of it
  // The image: only the start frame here; GenerateData brings the others one at a time.
  if (auto * image = const_cast<SequenceType *>(this->GetImage()))
  {
    if (m_StartFrame < this->GetNumberOfFrames())
    {
      image->SetRequestedRegion(SequenceFrameExtractor<SequenceType>::FrameRegion(image, m_StartFrame));
    }
  }
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::HoldBase(Stages & stages, unsigned int t) const
{
  if (!m_BasePlanes.empty())
  {
    stages.Registration->SetBasePlane(m_BasePlanes[t].Point, m_BasePlanes[t].Normal);
    stages.DeformableFilter->SetBasePlane(m_BasePlanes[t].Point, m_BasePlanes[t].Normal);
  }
}

template <typename TImage4D>
auto
TemporalMeshTracker<TImage4D>::Fit(Stages & stages, const ModelType * model, const FrameType * frame,
                                   const PositionsType & rest, unsigned int t) -> ModelPointer
{
  DeformableFilterType * deform = stages.DeformableFilter;
  deform->SetImage(frame);
  deform->SetRestPositions(rest);
  // A base plane estimated from thick slices can move by a whole slice between frames; held there at once, the
  // basal tetrahedra are crushed. So a fit that fails with base planes is tried again with the base brought to the
  // frame's plane in 2, then 4 sub-steps from the plane through the model's basal rim, each fit from the last (the
  // rest shape stays); one part is the plain fit.
  const bool   planes = !m_BasePlanes.empty();
  double       height = 0.0; // of the model's rim above the frame's plane
  unsigned int count = 0;
  for (IdentifierType v = 0; planes && v < model->GetNumberOfPoints(); ++v)
  {
    if (model->GetSurfaceTag(v) & static_cast<int>(SurfaceTagFlag::Base))
    {
      height += (model->GetPoint(v) - m_BasePlanes[t].Point) * m_BasePlanes[t].Normal;
      ++count;
    }
  }
  height = count > 0 ? height / count : 0.0;
  std::string failure;
  for (const unsigned int parts : { 1u, 2u, 4u })
  {
    try
    {
      ModelPointer      last;
      const ModelType * current = model;
      for (unsigned int m = 1; m <= parts; ++m)
      {
        if (planes)
        {
          const Plane & target = m_BasePlanes[t];
          deform->SetBasePlane(target.Point + target.Normal * (height * (parts - m) / parts), target.Normal);
        }
        deform->SetInput(current);
        deform->Update();
        stages.Iterations[t] += deform->GetNumberOfIterations();
        stages.VertexSearches += deform->GetNumberOfVertexSearches();
        if (deform->GetReachedIterationLimit() &&
            (stages.FramesAtIterationCap.empty() || stages.FramesAtIterationCap.back() != t))
        {
          stages.FramesAtIterationCap.push_back(t);
        }
        last = ModelType::New();
        last->DeepCopy(deform->GetOutput());
        current = last;
      }
      if (parts > 1)
      {
        stages.FramesFittedInSubSteps.push_back(t);
      }
      return last;
    }
    catch (const ProcessAborted &)
    {
      throw;
    }
    catch (const ExceptionObject & e)
    {
      if (failure.empty())
      {
        failure = e.GetDescription();
      }
      if (!planes)
      {
        break;
      }
    }
  }
  itkExceptionMacro("frame " << t << ", local fit: " << failure);
}

template <typename TImage4D>
auto
TemporalMeshTracker<TImage4D>::Track(Stages & stages, const ModelType * previous, const PositionsType & startRest,
                                     const FrameType * frame, unsigned int t) -> ModelPointer
{
  const ModelType * start = previous;
  ModelPointer      registered;
  PositionsType     rest = m_RestShapeMode == RestShapeModeType::StartFrame ? startRest : PositionsType();
  if (m_GlobalRegistration)
  {
    RegistrationType * registration = stages.Registration;
    this->HoldBase(stages, t);
    registration->SetInput(previous);
    registration->SetImage(frame);
    registration->SetInitialTransform(nullptr);
    try
    {
      registration->Update();
    }
    catch (const ExceptionObject & e)
    {
      itkExceptionMacro("frame " << t << ", global registration: " << e.GetDescription());
    }
    registered = ModelType::New();
    registered->DeepCopy(registration->GetOutput());
    start = registered;
    // The start shape moves with the global transform, so that the elastic energy sees only local deformation.
    const auto * transform = registration->GetTransform();
    for (auto & p : rest)
    {
      p = transform->TransformPoint(p);
    }
  }
  if (m_RestShapeMode == RestShapeModeType::PreviousFrame)
  {
    rest = TetrahedralMeshTopology::GetPositions(start);
  }
  return this->Fit(stages, start, frame, rest, t);
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::GenerateData()
{
  const ModelType *  input = this->GetInput();
  const unsigned int N = this->GetNumberOfFrames();
  const unsigned int s = m_StartFrame;
  input->CheckTetrahedra();
  input->CheckArrays();
  m_IterationsPerFrame.assign(N, 0);
  m_FramesAtIterationCap.clear();
  m_FramesNotBlended.clear();
  m_FramesFittedInSubSteps.clear();
  m_CycleClosureError = 0.0;
  m_NumberOfVertexSearches = 0;

  // Work units for progress: the start fit, N - 1 forward frames, and the backward pass (or its first frame).
  const double total = 1.0 + (N - 1) + (N > 1 ? (m_BidirectionalTracking ? N - 1 : 1) : 0);
  double       done = 0.0;
  const auto   step = [&](PassType pass, unsigned int frame) {
    m_CurrentPass = pass;
    m_CurrentFrame = frame;
    done += 1.0;
    this->UpdateProgress(static_cast<float>(done / total));
    this->InvokeEvent(IterationEvent());
  };
  const auto checkAbort = [&](unsigned int frame) {
    if (this->GetAbortGenerateData())
    {
      ProcessAborted e(__FILE__, __LINE__);
      e.SetDescription("TemporalMeshTracker aborted before frame " + std::to_string(frame));
      throw e;
    }
  };

  // Each frame as it is requested: a blank or non-finite one is data missing from the study, which the fit would
  // only report as a divergence. One pass at a time reads the upstream pipeline.
  std::mutex upstream;
  const auto frameAt = [this, &upstream](unsigned int t) {
    typename FrameType::Pointer frame;
    {
      const std::lock_guard<std::mutex> lock(upstream);
      frame = SequenceFrameExtractor<SequenceType>::Extract(this->GetImage(), t);
    }
    const typename FrameType::PixelType * p = frame->GetBufferPointer();
    const SizeValueType                   n = frame->GetBufferedRegion().GetNumberOfPixels();
    bool                                  blank = true;
    for (SizeValueType i = 0; i < n; ++i)
    {
      if (!std::isfinite(static_cast<double>(p[i])))
      {
        itkExceptionMacro("frame " << t << " has the non-finite value " << p[i] << " at voxel " << i);
      }
      blank = blank && p[i] == p[0];
    }
    if (n > 0 && blank)
    {
      itkExceptionMacro("frame " << t << " is blank (every pixel " << p[0]
                                 << "): a phase is missing from the sequence");
    }
    return frame;
  };

  // The start frame: the input as it is, or registered and fitted from the initial transform.
  Stages owned{ m_Registration, m_DeformableFilter, std::vector<unsigned int>(N, 0), {}, {}, 0 };
  m_DeformableFilter->SetCollapseReferencePositions({});
  ModelPointer startFit = ModelType::New();
  {
    auto frame = frameAt(s);
    if (m_InitialTransform)
    {
      this->HoldBase(owned, s);
      m_Registration->SetInput(input);
      m_Registration->SetImage(frame);
      m_Registration->SetInitialTransform(m_InitialTransform);
      try
      {
        m_Registration->Update();
      }
      catch (const ExceptionObject & e)
      {
        itkExceptionMacro("frame " << s << ", registration of the start frame: " << e.GetDescription());
      }
      if (m_Registration->GetReachedIterationLimit())
      {
        owned.FramesAtIterationCap.push_back(s);
      }
      auto registered = ModelType::New();
      registered->DeepCopy(m_Registration->GetOutput());
      startFit = this->Fit(owned, registered, frame, TetrahedralMeshTopology::GetPositions(registered), s);
    }
    else
    {
      startFit->DeepCopy(input);
    }
  }
  step(PassType::StartFrameFit, s);
  const PositionsType startPositions = TetrahedralMeshTopology::GetPositions(startFit);
  // Each frame's rest shape is the previous fit: measured from it, the backtracking's floor (a tenth of the rest
  // volume) would fall at every frame, and on SCD0000201 a tetrahedron went from 0.76 to 3.5e-5 mm^3 through the
  // cycle (at a 3000-step cap, degenerate in frame 0). The start fit sets it for every frame.
  m_DeformableFilter->SetCollapseReferencePositions(startPositions);

  // The passes: on the owned stages one after the other, or on two clones at once (each with half the work units,
  // since the two threads share the cores).
  const unsigned int backwardSteps = N > 1 ? (m_BidirectionalTracking ? N - 1 : 1) : 0;
  const bool         concurrent = m_ConcurrentPasses && backwardSteps > 1;
  Stages             forwardStages = owned;
  Stages             backwardStages{ m_Registration, m_DeformableFilter, std::vector<unsigned int>(N, 0), {}, {}, 0 };
  if (concurrent)
  {
    for (Stages * stages : { &forwardStages, &backwardStages })
    {
      stages->Registration = m_Registration->Clone();
      stages->DeformableFilter = m_DeformableFilter->Clone();
      stages->Registration->SetNumberOfWorkUnits(std::max(1u, m_Registration->GetNumberOfWorkUnits() / 2));
      stages->DeformableFilter->SetNumberOfWorkUnits(std::max(1u, m_DeformableFilter->GetNumberOfWorkUnits() / 2));
    }
  }
  std::vector<ModelPointer> forward(N), backward(N);
  forward[s] = startFit;
  if (N > 1)
  {
    // A pass on its own thread updates its stages with its own copy as input: the pipeline writes to its inputs.
    backward[s] = startFit;
    if (concurrent)
    {
      backward[s] = ModelType::New();
      backward[s]->DeepCopy(startFit);
    }
  }
  // Backward from the start frame: all of it when blending, else its first frame for the closure error.
  const auto backwardPass = [&](const std::function<bool(unsigned int)> & proceed,
                                const std::function<void(unsigned int)> & finished) {
    const PositionsType startRest = startPositions;
    for (unsigned int k = 1; k <= backwardSteps; ++k)
    {
      const unsigned int t = (s + N - k) % N;
      if (!proceed(t))
      {
        return;
      }
      auto frame = frameAt(t);
      backward[t] = this->Track(backwardStages, backward[(t + 1) % N], startRest, frame, t);
      finished(t);
    }
  };

  // The backward pass's thread, when concurrent: it reports each frame it finishes and stops between frames when
  // asked; the calling thread reports them (observers run on it only) and joins it on every way out.
  std::mutex               reportMutex;
  std::condition_variable  reported;
  std::deque<unsigned int> finishedFrames;
  bool                     backwardDone = false;
  std::exception_ptr       backwardError;
  std::atomic<bool>        stop{ false };
  std::thread              worker;
  struct Joiner
  {
    std::atomic<bool> & Stop;
    std::thread &       Worker;
    ~Joiner()
    {
      Stop = true;
      if (Worker.joinable())
      {
        Worker.join();
      }
    }
  } joiner{ stop, worker };
  const auto reportBackward = [&](bool wait) {
    for (;;)
    {
      std::deque<unsigned int> frames;
      bool                     passOver;
      {
        std::unique_lock<std::mutex> lock(reportMutex);
        if (wait)
        {
          reported.wait(lock, [&] { return backwardDone || !finishedFrames.empty(); });
        }
        frames.swap(finishedFrames);
        passOver = backwardDone;
      }
      for (const unsigned int t : frames)
      {
        step(PassType::Backward, t);
        checkAbort((t + N - 1) % N); // the pass's next frame
      }
      if (!wait || (passOver && frames.empty()))
      {
        break;
      }
    }
  };
  if (concurrent)
  {
    worker = std::thread([&] {
      std::exception_ptr error;
      try
      {
        backwardPass([&](unsigned int) { return !stop; },
                     [&](unsigned int t) {
                       const std::lock_guard<std::mutex> lock(reportMutex);
                       finishedFrames.push_back(t);
                       reported.notify_one();
                     });
      }
      catch (...)
      {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(reportMutex);
      backwardError = error;
      backwardDone = true;
      reported.notify_one();
    });
  }

  PositionsType startRest = startPositions;
  for (unsigned int k = 1; k < N; ++k)
  {
    const unsigned int t = (s + k) % N;
    checkAbort(t);
    auto frame = frameAt(t);
    forward[t] = this->Track(forwardStages, forward[(t + N - 1) % N], startRest, frame, t);
    step(PassType::Forward, t);
    if (concurrent)
    {
      reportBackward(false);
      const std::lock_guard<std::mutex> lock(reportMutex);
      if (backwardError)
      {
        std::rethrow_exception(backwardError);
      }
    }
  }
  if (concurrent)
  {
    reportBackward(true);
    worker.join();
    if (backwardError)
    {
      std::rethrow_exception(backwardError);
    }
  }
  else
  {
    backwardPass(
      [&](unsigned int t) {
        checkAbort(t);
        return true;
      },
      [&](unsigned int t) { step(PassType::Backward, t); });
  }
  // What the fits reported, in the order of the passes one after the other.
  for (const Stages * stages : { &forwardStages, &backwardStages })
  {
    for (unsigned int t = 0; t < N; ++t)
    {
      m_IterationsPerFrame[t] += stages->Iterations[t];
    }
    for (const unsigned int t : stages->FramesAtIterationCap)
    {
      if (m_FramesAtIterationCap.empty() || m_FramesAtIterationCap.back() != t)
      {
        m_FramesAtIterationCap.push_back(t);
      }
    }
    m_NumberOfVertexSearches += stages->VertexSearches;
    m_FramesFittedInSubSteps.insert(
      m_FramesFittedInSubSteps.end(), stages->FramesFittedInSubSteps.begin(), stages->FramesFittedInSubSteps.end());
  }
  if (N > 1)
  {
    const unsigned int last = (s + N - 1) % N;
    const auto         a = TetrahedralMeshTopology::GetPositions(forward[last]);
    const auto         b = TetrahedralMeshTopology::GetPositions(backward[last]);
    for (SizeValueType v = 0; v < a.size(); ++v)
    {
      m_CycleClosureError += a[v].EuclideanDistanceTo(b[v]) / a.size();
    }
  }

  // Outputs: the input's arrays, the frame's positions, the displacement from the start fit.
  const auto tets = input->GetTetrahedra();
  for (unsigned int t = 0; t < N; ++t)
  {
    const unsigned int k = (t + N - s) % N; // steps forward from the start
    PositionsType      positions = TetrahedralMeshTopology::GetPositions(forward[t]);
    if (m_BidirectionalTracking && k > 0 && N > 1)
    {
      const double  w = static_cast<double>(N - k) / N;
      const auto    b = TetrahedralMeshTopology::GetPositions(backward[t]);
      PositionsType blended(positions.size());
      for (SizeValueType v = 0; v < positions.size(); ++v)
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          blended[v][d] = w * positions[v][d] + (1.0 - w) * b[v][d];
        }
      }
      bool valid = true;
      for (const auto & c : tets)
      {
        if (!(TetrahedronGeometry::SignedVolume(blended[c[0]], blended[c[1]], blended[c[2]], blended[c[3]]) > 0.0))
        {
          valid = false;
          break;
        }
      }
      if (valid)
      {
        positions = blended;
      }
      else
      {
        m_FramesNotBlended.push_back(t);
        if (w < 0.5)
        {
          positions = b;
        }
      }
    }
    ModelType * output = this->GetOutput(t);
    output->DeepCopy(input);
    ModelDataArray & displacement = output->AddPointArray("Displacement", 3, ModelDataArray::ValueKind::Real);
    for (SizeValueType v = 0; v < positions.size(); ++v)
    {
      output->SetPoint(v, positions[v]);
      for (unsigned int d = 0; d < 3; ++d)
      {
        displacement(v, d) = positions[v][d] - startPositions[v][d];
      }
    }
    output->SetBufferedRegionToLargestPossibleRegion();
  }
}

template <typename TImage4D>
void
TemporalMeshTracker<TImage4D>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "StartFrame: " << m_StartFrame << std::endl;
  os << indent << "RestShapeMode: " << m_RestShapeMode << std::endl;
  os << indent << "GlobalRegistration: " << m_GlobalRegistration << std::endl;
  os << indent << "BidirectionalTracking: " << m_BidirectionalTracking << std::endl;
  os << indent << "ConcurrentPasses: " << m_ConcurrentPasses << std::endl;
  os << indent << "InitialTransform: " << (m_InitialTransform ? "set" : "none") << std::endl;
  os << indent << "BasePlanes: " << m_BasePlanes.size() << std::endl;
  os << indent << "CycleClosureError: " << m_CycleClosureError << " mm" << std::endl;
  os << indent << "Registration:" << std::endl;
  m_Registration->Print(os, indent.GetNextIndent());
  os << indent << "DeformableFilter:" << std::endl;
  m_DeformableFilter->Print(os, indent.GetNextIndent());
}
} // namespace itk

#endif
