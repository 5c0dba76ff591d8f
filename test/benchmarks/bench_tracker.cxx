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
// TemporalMeshTracker (section 5): the 15-frame bright-blood phantom (256 x 256 x 18, Rician noise) tracked with
// the 10,152-tet generic model, set up by CardiacMotionAnalyzer from the image alone, against the baseline of
// fitting every frame independently from the generic model (the affine registration, then the same local fit,
// the approach before tracking). Arguments: the number of frames, and 0 for a sequence rendered before the timing
// (the time is the fitting's alone) or 1 for one streamed from the phantom source (each frame rendered when
// asked for, inside the timing; the tracker asks for each frame once per pass). Counters: seconds per frame, the
// sequence's buffered megabytes after the run (streamed: one frame), and the EF error against the phantom's
// exact volumes.

#include "itkCardiacMotionAnalyzer.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkSequenceFrameExtractor.h"

#include <benchmark/benchmark.h>

namespace
{
using SequenceType = itk::Image<float, 4>;
using SourceType = itk::CardiacPhantomImageSource<SequenceType>;
using AnalyzerType = itk::CardiacMotionAnalyzer<SequenceType>;

SourceType::Pointer
Phantom(unsigned int frames)
{
  auto source = SourceType::New();
  source->SetGridPreset(SourceType::GridPresetType::BFFE256x256x18);
  source->SetNumberOfFrames(frames);
  source->SetNoise(SourceType::NoiseType::Rician);
  source->SetSignalToNoiseRatio(20.0);
  return source;
}

double
ExactEjectionFraction(SourceType * source)
{
  std::vector<double> v;
  for (unsigned int t = 0; t < source->GetNumberOfFrames(); ++t)
    v.push_back(source->GetModifiablePhantom()->GetCavityVolume(source->GetFramePhase(t)));
  return itk::VentricularFunction::SummarizeVolumeCurve(v).EjectionFraction;
}

// The local fit as the case asks: argument 2 is its MatchReuseDistance in micrometres (0: every vertex searched at
// every step), argument 3 whether the tracker runs its two passes at once (1, the analyzer's default) or one after
// the other (0).
void
ConfigureFit(benchmark::State & state, AnalyzerType * analyzer)
{
  auto * deform = analyzer->GetModifiableTracker()->GetModifiableDeformableFilter();
  deform->SetMatchReuseDistance(1e-3 * static_cast<double>(state.range(2)));
  analyzer->GetModifiableTracker()->SetConcurrentPasses(state.range(3) != 0);
}

void
SetCounters(benchmark::State & state, unsigned int frames, const SequenceType * sequence, double ef, double exact,
            unsigned long steps, unsigned long searches)
{
  // The work done, which the time follows: steps of the local fits (all passes and rest-shape updates), and the
  // surface vertices searched in them.
  state.counters["fit_steps"] = static_cast<double>(steps);
  state.counters["vertex_searches"] = static_cast<double>(searches);
  state.counters["seconds_per_frame"] = benchmark::Counter(
    static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["sequence_MB_buffered"] = sequence->GetBufferedRegion().GetNumberOfPixels() * sizeof(float) / 1e6;
  state.counters["EF_error_points"] = 100.0 * (ef - exact);
}

void
BM_Tracker_Module(benchmark::State & state)
{
  const auto                 frames = static_cast<unsigned int>(state.range(0));
  double                     ef = 0.0, exact = 0.0;
  unsigned long              steps = 0, searches = 0;
  SequenceType::ConstPointer sequence;
  for (auto _ : state)
  {
    state.PauseTiming();
    auto source = Phantom(frames);
    if (state.range(1) == 0)
    {
      source->Update(); // buffered: the time is the tracking's alone
    }
    auto analyzer = AnalyzerType::New();
    analyzer->SetSequence(source->GetOutput());
    analyzer->Initialize();
    ConfigureFit(state, analyzer);
    state.ResumeTiming();
    analyzer->Track();
    state.PauseTiming();
    analyzer->Quantify();
    ef = analyzer->GetSummary().Closed.EjectionFraction;
    exact = ExactEjectionFraction(source);
    sequence = source->GetOutput();
    steps = 0;
    for (const auto n : analyzer->GetModifiableTracker()->GetIterationsPerFrame())
      steps += n;
    searches = analyzer->GetModifiableTracker()->GetNumberOfVertexSearches(); // its clones' too
    state.ResumeTiming();
  }
  SetCounters(state, frames, sequence, ef, exact, steps, searches);
}

// Baseline: every frame fitted on its own from the generic model, with the tracker's own (identically
// configured) registration and local fit, the start pose and base plane of the frame from the initialiser.
void
BM_Tracker_IndependentFits(benchmark::State & state)
{
  const auto                 frames = static_cast<unsigned int>(state.range(0));
  double                     ef = 0.0, exact = 0.0;
  unsigned long              steps = 0, searches = 0;
  SequenceType::ConstPointer sequence;
  for (auto _ : state)
  {
    state.PauseTiming();
    auto source = Phantom(frames);
    if (state.range(1) == 0)
    {
      source->Update();
    }
    auto analyzer = AnalyzerType::New();
    analyzer->SetSequence(source->GetOutput());
    analyzer->Initialize();
    ConfigureFit(state, analyzer);
    auto * tracker = analyzer->GetModifiableTracker();
    auto * registration = tracker->GetModifiableRegistration();
    auto * deform = tracker->GetModifiableDeformableFilter();
    state.ResumeTiming();
    std::vector<double> volumes;
    steps = 0;
    searches = 0;
    for (unsigned int t = 0; t < frames; ++t)
    {
      auto         frame = itk::SequenceFrameExtractor<SequenceType>::Extract(source->GetOutput(), t);
      const auto & plane = tracker->GetBasePlanes()[t];
      registration->SetInput(analyzer->GetModifiableModelSource()->GetOutput());
      registration->SetImage(frame);
      registration->SetInitialTransform(tracker->GetInitialTransform());
      registration->SetBasePlane(plane.Point, plane.Normal);
      registration->Update();
      deform->SetInput(registration->GetOutput());
      deform->SetImage(frame);
      deform->SetBasePlane(plane.Point, plane.Normal);
      deform->Update();
      steps += deform->GetNumberOfIterations();
      searches += deform->GetNumberOfVertexSearches();
      const itk::TetrahedralMeshTopology topology(deform->GetOutput());
      volumes.push_back(itk::VentricularFunction::CavityVolume(deform->GetOutput(), topology));
    }
    state.PauseTiming();
    ef = itk::VentricularFunction::SummarizeVolumeCurve(volumes).EjectionFraction;
    exact = ExactEjectionFraction(source);
    sequence = source->GetOutput();
    state.ResumeTiming();
  }
  SetCounters(state, frames, sequence, ef, exact, steps, searches);
}
} // namespace

namespace
{
// Arguments: frames; whether the phantom is streamed (1: each frame rendered when the stage asks for it, inside the
// timing, and only one frame buffered at a time) or rendered whole before the timing (0); the local fit's
// MatchReuseDistance in micrometres (0 by default; 50, a tenth of the profile step); the tracker's passes one after
// the other (0) or at once (1; the baseline fits its frames one after the other either way).
void
TrackerCases(benchmark::internal::Benchmark * b)
{
  b->Args({ 15, 0, 0, 0 })->Args({ 15, 0, 0, 1 })->Args({ 15, 0, 50, 0 })->Args({ 15, 1, 0, 1 });
  b->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
}
} // namespace

BENCHMARK(BM_Tracker_Module)->Apply(TrackerCases);
BENCHMARK(BM_Tracker_IndependentFits)->Apply(TrackerCases);

BENCHMARK_MAIN();
