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
#ifndef dbmRegistrationHelpers_h
#define dbmRegistrationHelpers_h

// Shared by the registration tests and bench_registration: the phantom frames of the paper's modalities,
// their boundary criteria, start poses, and the score of a fit against the phantom's exact surfaces.

#include "itkBoundaryPointSearch.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkSymmetricAffineICPRegistration.h"
#include "itkTetrahedralMeshTopology.h"

#include <cmath>
#include <map>
#include <ostream>

namespace dbm_registration
{
using ImageType = itk::Image<float, 3>;
using SearchType = itk::BoundaryPointSearch<ImageType>;
using RegistrationType = itk::SymmetricAffineICPRegistration<ImageType>;
using SourceType = itk::CardiacPhantomImageSource<ImageType>;
using ModelType = itk::BiomechanicalModel;
using Surface = SearchType::SurfaceClass;

enum class Modality : int
{
  BrightBlood,
  BlackBlood,
  SPECT
};

// For GoogleTest, which prints a parameter as its bytes otherwise; also the parameterised tests' names.
inline void
PrintTo(Modality modality, std::ostream * os)
{
  *os << (modality == Modality::BrightBlood ? "bFFE" : modality == Modality::BlackBlood ? "blackblood" : "SPECT");
}

// The tests' scanner, on a phantom source whose grid is set: Gaussian noise at SNR 10 for SPECT; for MR Rician
// noise at SNR 20 and the field of view cropped to 128 x 128 pixels around the heart (166 mm), to keep tests short.
template <typename TSource>
void
AsScanned(TSource * source, bool spect)
{
  source->SetNoise(spect ? TSource::NoiseType::Gaussian : TSource::NoiseType::Rician);
  source->SetSignalToNoiseRatio(spect ? 10.0 : 20.0);
  if (!spect)
  {
    itk::Size<3> size = source->GetSize();
    size[0] = size[1] = 128;
    source->SetSizeKeepingCentre(size);
  }
}

// The preset grid of a modality (the paper's sequences).
inline itk::CardiacPhantomImageSourceEnums::GridPreset
Preset(Modality modality)
{
  using Grid = itk::CardiacPhantomImageSourceEnums::GridPreset;
  return modality == Modality::SPECT         ? Grid::SPECT64
         : modality == Modality::BrightBlood ? Grid::BFFE256x256x18
                                             : Grid::BlackBlood256x256x9;
}

// The phantom as the scanner would give it: the paper's grids (cropped around the heart), with noise.
inline SourceType::Pointer
Frame(Modality modality)
{
  auto source = SourceType::New();
  source->SetGridPreset(Preset(modality));
  AsScanned(source.GetPointer(), modality == Modality::SPECT);
  source->SetShadingAmplitude(0.2);
  source->Update();
  return source;
}

// Boundary criteria of the three modalities, from the phantom's tissue intensities (myocardium on the model's
// side of the endocardium and of the epicardium).
inline void
Configure(SearchType * search, Modality modality, double extent)
{
  SearchType::SurfaceParameters endo, epi;
  endo.Extent = epi.Extent = extent;
  switch (modality)
  {
    case Modality::BrightBlood: // myocardium 250, blood 800, background 100
      endo.GradientSign = +1;
      endo.InsideMinimum = epi.InsideMinimum = 120;
      endo.InsideMaximum = epi.InsideMaximum = 450;
      endo.GradientThreshold = 100;
      epi.GradientThreshold = 40;
      break;
    case Modality::BlackBlood: // myocardium 600, blood 60, background 150
      endo.GradientSign = -1;
      endo.InsideMinimum = epi.InsideMinimum = 380;
      endo.InsideMaximum = epi.InsideMaximum = 900;
      endo.GradientThreshold = 100;
      epi.GradientThreshold = 60;
      break;
    case Modality::SPECT: // myocardium 1000, cavity 150, background 80
      endo.GradientSign = epi.GradientSign = -1;
      endo.InsideMinimum = epi.InsideMinimum = 500;
      endo.InsideMaximum = epi.InsideMaximum = 1600;
      endo.GradientThreshold = epi.GradientThreshold = 40;
      break;
  }
  search->SetSurfaceParameters(Surface::EndocardiumLV, endo);
  search->SetSurfaceParameters(Surface::Epicardium, epi);
}

// Mean distance (mm) of the model's endocardial and epicardial vertices (basal rim excluded) to the true
// surfaces at the phase, from dense samples of the phantom's exact surfaces.
inline double
MeanSurfaceDistance(const ModelType * model, const itk::CardiacPhantom * phantom, double phase)
{
  std::map<std::array<long, 3>, std::vector<itk::Point<double, 3>>> bins[2];
  const double                                                      cell = 4.0;
  const auto                                                        key = [cell](const itk::Point<double, 3> & p) {
    return std::array<long, 3>{ { static_cast<long>(std::floor(p[0] / cell)),
                                  static_cast<long>(std::floor(p[1] / cell)),
                                  static_cast<long>(std::floor(p[2] / cell)) } };
  };
  for (int s = 0; s < 2; ++s)
    for (int a = 0; a <= 300; ++a)
      for (int b = 0; b < 400; ++b)
      {
        const auto p = phantom->GetSurfacePoint(s == 1, a / 300.0, 2 * M_PI * b / 400.0, phase);
        bins[s][key(p)].push_back(p);
      }
  double       total = 0.0;
  unsigned int count = 0;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const int tag = model->GetSurfaceTag(v);
    if (tag == 0 || (tag & static_cast<int>(itk::SurfaceTagFlag::Base)))
    {
      continue;
    }
    const int  s = (tag & static_cast<int>(itk::SurfaceTagFlag::Epicardium)) ? 1 : 0;
    const auto p = model->GetPoint(v);
    const auto k = key(p);
    double     best = 1e300;
    for (long dx = -3; dx <= 3; ++dx)
      for (long dy = -3; dy <= 3; ++dy)
        for (long dz = -3; dz <= 3; ++dz)
        {
          const auto found = bins[s].find({ { k[0] + dx, k[1] + dy, k[2] + dz } });
          if (found != bins[s].end())
            for (const auto & q : found->second)
              best = std::min(best, p.EuclideanDistanceTo(q));
        }
    total += std::min(best, 12.0);
    ++count;
  }
  return total / count;
}

// The axis alignment of the generic model to the phantom, then a known rotation (degrees, about an oblique
// axis through the aligned centroid), offset (mm) and scale.
inline RegistrationType::TransformType::Pointer
StartPose(const ModelType * model, const itk::CardiacPhantom * phantom, double degrees, double offset, double scale)
{
  auto            aligned = RegistrationType::ComputeAxisAlignment(model, phantom->GetCenter(), phantom->GetLongAxis());
  const double    a = degrees * M_PI / 180.0;
  Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d(1, 1, 0.5).normalized()).toRotationMatrix();
  Eigen::Matrix3d A, P = scale * R;
  Eigen::Vector3d t, c(phantom->GetCenter()[0], phantom->GetCenter()[1], phantom->GetCenter()[2]);
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
      A(i, j) = aligned->GetMatrix()(i, j);
    t(i) = aligned->GetOffset()[i];
  }
  // x -> P (A x + t - c) + c + offset (0.6, -0.8, 0) * offset
  const Eigen::Matrix3d                             M = P * A;
  const Eigen::Vector3d                             u = P * (t - c) + c + offset * Eigen::Vector3d(0.6, -0.8, 0.0);
  auto                                              pose = RegistrationType::TransformType::New();
  RegistrationType::TransformType::MatrixType       matrix;
  RegistrationType::TransformType::OutputVectorType shift;
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
      matrix(i, j) = M(i, j);
    shift[i] = u(i);
  }
  pose->SetMatrix(matrix);
  pose->SetOffset(shift);
  return pose;
}

inline RegistrationType::Pointer
Register(const ModelType * model, const ImageType * image, Modality modality,
         const RegistrationType::TransformType * start,
         RegistrationType::CriterionType         criterion = RegistrationType::CriterionType::Symmetric)
{
  auto registration = RegistrationType::New();
  registration->SetInput(model);
  registration->SetImage(image);
  registration->SetInitialTransform(start);
  registration->SetCriterion(criterion);
  Configure(registration->GetModifiableBoundarySearch(), modality, modality == Modality::SPECT ? 24.0 : 20.0);
  registration->Update();
  return registration;
}
} // namespace dbm_registration

#endif
