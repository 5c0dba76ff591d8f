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
#ifndef dbmTrackingHelpers_h
#define dbmTrackingHelpers_h

// Shared by the tracker tests and bench_tracker: the phantom's 4D sequences in the paper's three modalities and
// a tracker configured for them (the boundary criteria of dbmRegistrationHelpers.h).

#include "dbmRegistrationHelpers.h"
#include "itkTemporalMeshTracker.h"

namespace dbm_tracking
{
using namespace dbm_registration;
using SequenceType = itk::Image<float, 4>;
using SequenceSourceType = itk::CardiacPhantomImageSource<SequenceType>;
using TrackerType = itk::TemporalMeshTracker<SequenceType>;

// The phantom's sequence as the scanner would give it (the paper's grid cropped around the heart, noise,
// shading); not updated, so that a tracker can stream it frame by frame.
inline SequenceSourceType::Pointer
Sequence(Modality modality)
{
  auto source = SequenceSourceType::New();
  source->SetGridPreset(Preset(modality));
  AsScanned(source.GetPointer(), modality == Modality::SPECT);
  source->SetShadingAmplitude(0.2);
  return source;
}

// The tracker for a modality: fits the start frame from the generic model at the given start pose, then
// tracks; the boundary criteria of the registration tests.
inline TrackerType::Pointer
Tracker(Modality modality, const ModelType * model, SequenceSourceType * sequence,
        const RegistrationType::TransformType * start)
{
  auto tracker = TrackerType::New();
  tracker->SetInput(model);
  tracker->SetImage(sequence->GetOutput());
  tracker->SetInitialTransform(start);
  Configure(tracker->GetModifiableRegistration()->GetModifiableBoundarySearch(),
            modality,
            modality == Modality::SPECT ? 24.0 : 20.0);
  auto * deform = tracker->GetModifiableDeformableFilter();
  Configure(deform->GetModifiableBoundarySearch(), modality, modality == Modality::SPECT ? 12.0 : 8.0);
  deform->SetExternalWeight(0.03);
  deform->SetDamping(1.0);
  deform->SetMaximumNumberOfIterations(400);
  deform->SetConvergenceTolerance(1e-3);
  return tracker;
}
} // namespace dbm_tracking

#endif
