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
#include "dbmTestHelpers.h"
#include "dbmTrackingHelpers.h"
#include "itkLeftVentricleModelSource.h"
#include "itkMyocardialStrainFilter.h"
#include "itkVentricularFunction.h"

#include <gtest/gtest.h>

#include "itkCommand.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace
{
using namespace dbm_tracking;

} // namespace


namespace
{
// A phantom sequence that records every region the pipeline asks it for.
class RecordingSequenceSource : public SequenceSourceType
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(RecordingSequenceSource);
  using Self = RecordingSequenceSource;
  using Superclass = SequenceSourceType;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  std::vector<SequenceType::RegionType> Requests;

protected:
  RecordingSequenceSource() = default;
  void
  GenerateData() override
  {
    Requests.push_back(this->GetOutput()->GetRequestedRegion());
    Superclass::GenerateData();
  }
};

// The study with one frame damaged: every voxel of it set to value, or only those of column 5.
SequenceType::Pointer
Damaged(const SequenceType * study, unsigned int frame, float value, bool wholeFrame)
{
  return dbm_test::WithVoxelsSet(
    study,
    [&](const SequenceType::IndexType & i) {
      return i[3] == static_cast<itk::IndexValueType>(frame) && (wholeFrame || i[0] == 5);
    },
    value);
}

// A quick tracker on the SPECT phantom (8 frames of 64^3): few steps, the same for every run.
TrackerType::Pointer
QuickTracker(const SequenceType * sequence, const itk::CardiacPhantom * phantom)
{
  auto model = itk::LeftVentricleModelSource::New();
  model->SetNumberOfLongitudinalLayers(12);
  model->SetNumberOfCircumferentialSectors(12);
  model->SetNumberOfTransmuralLayers(2);
  model->Update();
  auto tracker = TrackerType::New();
  tracker->SetInput(model->GetOutput());
  tracker->SetImage(sequence);
  tracker->SetInitialTransform(
    RegistrationType::ComputeAxisAlignment(model->GetOutput(), phantom->GetCenter(), phantom->GetLongAxis()));
  Configure(tracker->GetModifiableRegistration()->GetModifiableBoundarySearch(), Modality::SPECT, 24.0);
  tracker->GetModifiableRegistration()->SetMaximumIterationsPerStage(5);
  Configure(tracker->GetModifiableDeformableFilter()->GetModifiableBoundarySearch(), Modality::SPECT, 12.0);
  tracker->GetModifiableDeformableFilter()->SetMaximumNumberOfIterations(15);
  return tracker;
}
} // namespace

TEST(TemporalMeshTracker, StreamsOneFramePerRequestAndEqualsTheBufferedResult)
{
  auto streamed = RecordingSequenceSource::New();
  streamed->SetGridPreset(SequenceSourceType::GridPresetType::SPECT64);
  streamed->SetNoise(SequenceSourceType::NoiseType::Gaussian);
  auto tracker = QuickTracker(streamed->GetOutput(), streamed->GetModifiablePhantom());
  // Connected before the update: the first outputs exist before the number of frames is known.
  const ModelType * last = tracker->GetOutput(7);
  tracker->Update();
  const unsigned int N = 8;
  ASSERT_EQ(tracker->GetNumberOfFrames(), N);
  EXPECT_EQ(last, tracker->GetOutput(7));
  // Every request is one frame: the start frame, N - 1 forward, and N - 2 backward (the first frame back is the
  // last one forward, still buffered).
  ASSERT_EQ(streamed->Requests.size(), 1 + (N - 1) + (N - 2));
  for (const auto & r : streamed->Requests)
  {
    EXPECT_EQ(r.GetSize(3), 1u);
    for (unsigned int d = 0; d < 3; ++d)
      EXPECT_EQ(r.GetSize(d), 64u);
  }
  EXPECT_EQ(streamed->Requests.front().GetIndex(3), 0);
  EXPECT_EQ(streamed->Requests[1].GetIndex(3), 1);
  EXPECT_EQ(streamed->Requests[N].GetIndex(3), static_cast<itk::IndexValueType>(N - 2));
  EXPECT_LE(streamed->GetOutput()->GetBufferedRegion().GetNumberOfPixels(), 64u * 64u * 64u);

  // The same sequence held whole in memory gives the same models, bit for bit.
  auto whole = SequenceSourceType::New();
  whole->SetGridPreset(SequenceSourceType::GridPresetType::SPECT64);
  whole->SetNoise(SequenceSourceType::NoiseType::Gaussian);
  whole->Update();
  SequenceType::Pointer buffered = whole->GetOutput();
  buffered->DisconnectPipeline();
  auto reference = QuickTracker(buffered, whole->GetModifiablePhantom());
  reference->Update();
  for (unsigned int t = 0; t < N; ++t)
  {
    double worst = 0.0;
    for (itk::IdentifierType v = 0; v < tracker->GetOutput(t)->GetNumberOfPoints(); ++v)
      worst =
        std::max(worst, tracker->GetOutput(t)->GetPoint(v).EuclideanDistanceTo(reference->GetOutput(t)->GetPoint(v)));
    EXPECT_EQ(worst, 0.0) << "frame " << t;
    // The input's arrays travel; the displacement is from the start frame's fit.
    EXPECT_TRUE(tracker->GetOutput(t)->HasCellArray("RegionLabel"));
    const auto & d = tracker->GetOutput(t)->GetPointArray("Displacement");
    for (itk::IdentifierType v = 0; v < tracker->GetOutput(t)->GetNumberOfPoints(); v += 97)
      for (unsigned int i = 0; i < 3; ++i)
        EXPECT_DOUBLE_EQ(d(v, i), tracker->GetOutput(t)->GetPoint(v)[i] - tracker->GetOutput(0)->GetPoint(v)[i]);
  }
  EXPECT_EQ(tracker->GetIterationsPerFrame().size(), N);
  EXPECT_GT(tracker->GetCycleClosureError(), 0.0);
}

TEST(TemporalMeshTracker, EventsAbortAndErrorsNameTheFrame)
{
  auto source = SequenceSourceType::New();
  source->SetGridPreset(SequenceSourceType::GridPresetType::SPECT64);
  auto                      tracker = QuickTracker(source->GetOutput(), source->GetModifiablePhantom());
  std::vector<unsigned int> frames;
  std::vector<float>        progress;
  auto                      onFrame = itk::CStyleCommand::New();
  onFrame->SetClientData(&frames);
  onFrame->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<unsigned int> *>(data)->push_back(static_cast<TrackerType *>(caller)->GetCurrentFrame());
  });
  tracker->AddObserver(itk::IterationEvent(), onFrame);
  auto onProgress = itk::CStyleCommand::New();
  onProgress->SetClientData(&progress);
  onProgress->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<TrackerType *>(caller)->GetProgress());
  });
  tracker->AddObserver(itk::ProgressEvent(), onProgress);
  tracker->BidirectionalTrackingOff();
  tracker->Update();
  // Start frame, 7 forward, then the first backward frame (for the closure error).
  EXPECT_EQ(frames, (std::vector<unsigned int>{ 0, 1, 2, 3, 4, 5, 6, 7, 7 }));
  ASSERT_FALSE(progress.empty());
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  // Abort after the third frame: no partial result, a ProcessAborted that says where.
  auto abortAt = itk::CStyleCommand::New();
  abortAt->SetCallback([](itk::Object * caller, const itk::EventObject &, void *) {
    auto * t = static_cast<TrackerType *>(caller);
    if (t->GetCurrentFrame() == 2)
      t->AbortGenerateDataOn();
  });
  tracker->AddObserver(itk::IterationEvent(), abortAt);
  tracker->Modified();
  EXPECT_THROW(tracker->Update(), itk::ProcessAborted);
  tracker->RemoveAllObservers();

  // A fit that fails is an error that names the frame and the stage's reason.
  tracker->SetStartFrame(3);
  tracker->GetModifiableDeformableFilter()->SetTimeStep(1e6);
  std::string text = dbm_test::ExceptionText([&] { tracker->Update(); });
  EXPECT_NE(text.find("frame 3, local fit"), std::string::npos) << text;
  EXPECT_NE(text.find("exceeds the stable step"), std::string::npos) << text;
  // With base planes the fit is tried again in sub-steps of the base; when they fail too, the first reason.
  std::vector<TrackerType::Plane> planes(8);
  for (auto & plane : planes)
    plane.Normal[2] = 1.0;
  tracker->SetBasePlanes(planes);
  text = dbm_test::ExceptionText([&] { tracker->Update(); });
  EXPECT_NE(text.find("frame 3, local fit"), std::string::npos) << text;
  EXPECT_NE(text.find("exceeds the stable step"), std::string::npos) << text;
  EXPECT_TRUE(tracker->GetFramesFittedInSubSteps().empty());
  tracker->SetBasePlanes({});
  tracker->GetModifiableDeformableFilter()->SetTimeStep(0.0);
  tracker->SetStartFrame(8);
  text = dbm_test::ExceptionText([&] { tracker->Update(); });
  EXPECT_NE(text.find("start frame 8 is beyond the sequence's 8 frames"), std::string::npos) << text;
  tracker->SetStartFrame(0);
  tracker->SetBasePlanes(std::vector<TrackerType::Plane>(3));
  text = dbm_test::ExceptionText([&] { tracker->Update(); });
  EXPECT_NE(text.find("3 base planes given for a sequence of 8 frames"), std::string::npos) << text;
  tracker->SetBasePlanes({});
  (void)tracker->GetOutput(11);
  text = dbm_test::ExceptionText([&] { tracker->Update(); });
  EXPECT_NE(text.find("output 11 was requested but the sequence has 8 frames"), std::string::npos) << text;

  // A frame blank or not finite is data missing from the study, named as such rather than as a fit that diverged
  // (the blank frame before the check: "diverged at step 49 ... lower ExternalWeight").
  source->UpdateLargestPossibleRegion();
  for (const float value : { 0.0f, std::numeric_limits<float>::quiet_NaN() })
  {
    auto damagedTracker =
      QuickTracker(Damaged(source->GetOutput(), 2, value, value == 0.0f), source->GetModifiablePhantom());
    text = dbm_test::ExceptionText([&] { damagedTracker->Update(); });
    EXPECT_NE(text.find(value == 0.0f ? "frame 2 is blank (every pixel 0): a phase is missing"
                                      : "frame 2 has the non-finite value nan at voxel 5"),
              std::string::npos)
      << text;
  }
}

TEST(TemporalMeshTracker, ConcurrentPassesGiveTheSequentialResultBitForBit)
{
  auto source = SequenceSourceType::New();
  source->SetGridPreset(SequenceSourceType::GridPresetType::SPECT64);
  source->SetNoise(SequenceSourceType::NoiseType::Gaussian);
  // Settings beyond the defaults on both stages, so that a clone that missed one would show.
  const auto configure = [&](TrackerType * tracker) {
    tracker->GlobalRegistrationOn();
    tracker->GetModifiableRegistration()->SetConvergenceTolerance(0.02);
    auto * deform = tracker->GetModifiableDeformableFilter();
    deform->SetDamping(0.1);
    deform->VelocityQuenchOn();
    deform->MatchFlipDampingOn();
    deform->SetConvergenceWindow(3);
    deform->SetNumberOfRestShapeUpdates(1);
    deform->SetExternalWeight(0.15);
    deform->GetModifiableBoundarySearch()->SetMinimumWallThickness(2.0);
  };
  auto sequential = QuickTracker(source->GetOutput(), source->GetModifiablePhantom());
  configure(sequential);
  // One after the other, every fit is the owned filter's: its own count, summed, is the tracker's.
  itk::SizeValueType searched = 0;
  auto *             owned = sequential->GetModifiableDeformableFilter();
  owned->AddObserver(itk::EndEvent(),
                     [owned, &searched](const itk::EventObject &) { searched += owned->GetNumberOfVertexSearches(); });
  sequential->Update();
  EXPECT_EQ(sequential->GetNumberOfVertexSearches(), searched);
  EXPECT_GT(searched, 0u);
  auto concurrent = QuickTracker(source->GetOutput(), source->GetModifiablePhantom());
  configure(concurrent);
  concurrent->ConcurrentPassesOn();
  std::vector<std::pair<TrackerType::PassType, unsigned int>> events;
  std::vector<float>                                          progress;
  const TrackerType *                                         observed = concurrent;
  concurrent->AddObserver(itk::IterationEvent(), [observed, &events](const itk::EventObject &) {
    events.emplace_back(observed->GetCurrentPass(), observed->GetCurrentFrame());
  });
  concurrent->AddObserver(itk::ProgressEvent(), [observed, &progress](const itk::EventObject &) {
    progress.push_back(observed->GetProgress());
  });
  concurrent->Update();

  const unsigned int N = 8;
  double             moved = 0.0;
  for (unsigned int t = 0; t < N; ++t)
  {
    ASSERT_EQ(concurrent->GetOutput(t)->GetNumberOfPoints(), sequential->GetOutput(t)->GetNumberOfPoints());
    double worst = 0.0;
    for (itk::IdentifierType v = 0; v < concurrent->GetOutput(t)->GetNumberOfPoints(); ++v)
    {
      worst = std::max(
        worst, concurrent->GetOutput(t)->GetPoint(v).EuclideanDistanceTo(sequential->GetOutput(t)->GetPoint(v)));
      moved = std::max(
        moved, concurrent->GetOutput(t)->GetPoint(v).EuclideanDistanceTo(concurrent->GetOutput(0)->GetPoint(v)));
    }
    EXPECT_EQ(worst, 0.0) << "frame " << t;
  }
  EXPECT_GT(moved, 1.0); // the model moves through the cycle: equal results are not two copies of the input
  EXPECT_EQ(concurrent->GetIterationsPerFrame(), sequential->GetIterationsPerFrame());
  EXPECT_EQ(concurrent->GetFramesAtIterationCap(), sequential->GetFramesAtIterationCap());
  EXPECT_EQ(concurrent->GetFramesFittedInSubSteps(), sequential->GetFramesFittedInSubSteps());
  EXPECT_EQ(concurrent->GetFramesNotBlended(), sequential->GetFramesNotBlended());
  EXPECT_EQ(concurrent->GetCycleClosureError(), sequential->GetCycleClosureError());
  EXPECT_EQ(concurrent->GetNumberOfVertexSearches(), sequential->GetNumberOfVertexSearches());
  EXPECT_GT(concurrent->GetCycleClosureError(), 0.0);
  // Every frame reported once per pass, each pass in its own order, from the calling thread.
  ASSERT_EQ(events.size(), 1 + 2 * (N - 1));
  EXPECT_EQ(events.front(), std::make_pair(TrackerType::PassType::StartFrameFit, 0u));
  std::vector<unsigned int> forwardFrames, backwardFrames;
  for (const auto & e : events)
  {
    if (e.first == TrackerType::PassType::Forward)
      forwardFrames.push_back(e.second);
    if (e.first == TrackerType::PassType::Backward)
      backwardFrames.push_back(e.second);
  }
  EXPECT_EQ(forwardFrames, (std::vector<unsigned int>{ 1, 2, 3, 4, 5, 6, 7 }));
  EXPECT_EQ(backwardFrames, (std::vector<unsigned int>{ 7, 6, 5, 4, 3, 2, 1 }));
  ASSERT_FALSE(progress.empty());
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  // An abort asked at a backward frame stops both passes; the tracker does not hang and returns nothing partial.
  TrackerType * aborting = concurrent;
  concurrent->AddObserver(itk::IterationEvent(), [aborting](const itk::EventObject &) {
    if (aborting->GetCurrentPass() == TrackerType::PassType::Backward && aborting->GetCurrentFrame() == 6)
      aborting->AbortGenerateDataOn();
  });
  concurrent->Modified();
  const std::string aborted = dbm_test::ExceptionText([&] { concurrent->Update(); });
  EXPECT_NE(aborted.find("TemporalMeshTracker aborted before frame"), std::string::npos) << aborted;
  concurrent->RemoveAllObservers();
  concurrent->AbortGenerateDataOff();

  // A frame that either pass may reach first (the backward pass's second) is named as damaged, whichever does.
  source->UpdateLargestPossibleRegion();
  auto damagedTracker = QuickTracker(Damaged(source->GetOutput(), 6, 0.0f, true), source->GetModifiablePhantom());
  damagedTracker->ConcurrentPassesOn();
  const std::string text = dbm_test::ExceptionText([&] { damagedTracker->Update(); });
  EXPECT_NE(text.find("frame 6 is blank (every pixel 0): a phase is missing"), std::string::npos) << text;
}
