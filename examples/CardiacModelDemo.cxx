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
// CardiacModelDemo: the single-frame stages on built-in data only (the README's main job is
// CardiacMotionAnalysis on the phantom; this is the earlier demo, kept as a quick check of each stage). It
//  1. builds the generic left-ventricle model (section 2) and writes it as model.vtu (ParaView shows its AHA
//     segments, fibres and surface tags by name), checking its volumes against the analytic ones;
//  2. renders the beating phantom as a bright-blood cine MR (bFFE grid, Rician noise) at end-diastole and
//     end-systole (ed.nii.gz, es.nii.gz) and prints its exact volumes and ejection fraction;
//  3. samples the phantom's tissue labels sparsely (one voxel in 36 per slice), fills them back with the exact
//     Voronoi fill of section 4.1.1 and reports how many voxels get their true label;
//  4. fits the generic model to ED and to ES independently (affine ICP from the phantom's axes, then the
//     tensor-mass deformation), writes fitted-ed.vtu and fitted-es.vtu, checks the ED cavity within 5 % and
//     reports the ejection fraction of the two fits (not checked: an independently fitted generic wall cannot
//     thicken, which is why TrackModel and CardiacMotionAnalysis track the cycle from the ED fit instead).

#include "itkBiomechanicalModelFileWriter.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkLeftVentricleModelSource.h"
#include "itkSymmetricAffineICPRegistration.h"
#include "itkTensorMassDeformableMeshFilter.h"
#include "itkVentricularFunction.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"
#include "itkVoronoiLabelFill.h"

#include "itkImageFileIntegrity.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkNiftiImageIOFactory.h"
#include "itksys/SystemTools.hxx"

#include <cmath>
#include <cstring>
#include <iostream>

int
main(int argc, char * argv[])
{
  std::string outputDirectory = "demo-output";
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--help") == 0)
    {
      std::cout << "Usage: " << argv[0] << " [--output-dir DIR]\n"
                << "  Runs the single-frame stages on built-in data (generic model, phantom): the model, the\n"
                << "  phantom at ED and ES, a Voronoi fill of sparse labels, and independent ICP + tensor-mass\n"
                << "  fits of ED and ES. Writes model.vtu, ed.nii.gz, es.nii.gz, sparse-labels.nii.gz,\n"
                << "  filled-labels.nii.gz, fitted-ed.vtu and fitted-es.vtu to DIR (default demo-output).\n"
                << "  Exits non-zero if a checked result (volumes, fill, ED fit within 5 %) disagrees with\n"
                << "  the known exact value. The whole cycle: CardiacMotionAnalysis --phantom bffe.\n";
      return 0;
    }
    if (std::strcmp(argv[i], "--output-dir") == 0 && i + 1 < argc)
    {
      outputDirectory = argv[++i];
    }
    else
    {
      std::cerr << "unknown option " << argv[i] << " (see --help)\n";
      return 1;
    }
  }
  itk::NiftiImageIOFactory::RegisterOneFactory();
  itksys::SystemTools::MakeDirectory(outputDirectory);
  bool ok = true;
  try
  {
    // 1. The generic model.
    auto modelSource = itk::LeftVentricleModelSource::New();
    modelSource->Update();
    const itk::BiomechanicalModel * model = modelSource->GetOutput();
    const auto                      points = itk::TetrahedralMeshTopology::GetPositions(model);
    double                          volume = 0.0;
    for (const auto & t : model->GetTetrahedra())
    {
      volume += itk::TetrahedronGeometry::SignedVolume(points[t[0]], points[t[1]], points[t[2]], points[t[3]]);
    }
    auto modelWriter = itk::BiomechanicalModelFileWriter::New();
    modelWriter->SetInput(model);
    modelWriter->SetFileName(outputDirectory + "/model.vtu");
    modelWriter->Write();
    const double wallError = volume / modelSource->GetAnalyticMyocardiumVolume() - 1.0;
    std::cout << "generic model: " << model->GetNumberOfPoints() << " vertices, " << model->GetNumberOfCells()
              << " tetrahedra, myocardium " << volume / 1000 << " mL (analytic "
              << modelSource->GetAnalyticMyocardiumVolume() / 1000 << " mL, error " << 100 * wallError << " %)\n";
    ok = ok && std::abs(wallError) < 0.02;

    // 2. The phantom as bright-blood cine MR at ED and ES.
    using FrameType = itk::Image<float, 3>;
    using SourceType = itk::CardiacPhantomImageSource<FrameType>;
    auto source = SourceType::New();
    source->SetNoise(SourceType::NoiseType::Rician);
    source->SetSignalToNoiseRatio(20.0);
    source->SetShadingAmplitude(0.3);
    const itk::CardiacPhantom * phantom = source->GetModifiablePhantom();
    for (const double phase : { 0.0, phantom->GetEndSystolicPhase() })
    {
      source->SetPhase(phase);
      auto writer = itk::ImageFileWriter<FrameType>::New();
      writer->SetInput(source->GetOutput());
      writer->SetFileName(outputDirectory + (phase == 0.0 ? "/ed.nii.gz" : "/es.nii.gz"));
      itk::ImageFileIntegrity::Write(writer.GetPointer());
    }
    std::cout << "phantom (bFFE 256x256x18, 1.3 x 1.3 x 6 mm, oblique): EDV " << phantom->GetCavityVolume(0.0) / 1000
              << " mL, ESV " << phantom->GetCavityVolume(phantom->GetEndSystolicPhase()) / 1000 << " mL, EF "
              << phantom->GetTrueEjectionFraction() << " (exact)\n";

    // 3. Sparse labels -> exact Voronoi fill, compared with the true label image.
    using LabelImageType = itk::Image<unsigned char, 3>;
    using LabelSourceType = itk::CardiacPhantomImageSource<LabelImageType>;
    auto labels = LabelSourceType::New();
    labels->SetModality(LabelSourceType::ModalityType::TissueLabels);
    labels->Update();
    auto sparse = LabelImageType::New();
    sparse->CopyInformation(labels->GetOutput());
    sparse->SetRegions(labels->GetOutput()->GetLargestPossibleRegion());
    sparse->Allocate(true);
    itk::ImageRegionConstIteratorWithIndex<LabelImageType> it(labels->GetOutput(),
                                                              labels->GetOutput()->GetLargestPossibleRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      // Background is label 0 for the fill: shift the tissues by one so every class is a seed.
      if (it.GetIndex()[0] % 6 == 0 && it.GetIndex()[1] % 6 == 0)
      {
        sparse->SetPixel(it.GetIndex(), static_cast<unsigned char>(it.Get() + 1));
      }
    }
    auto fill = itk::VoronoiLabelFill<LabelImageType>::New();
    fill->SetInput(sparse);
    fill->Update();
    itk::SizeValueType agree = 0, total = 0;
    for (it.GoToBegin(); !it.IsAtEnd(); ++it, ++total)
    {
      agree += fill->GetOutput()->GetPixel(it.GetIndex()) == it.Get() + 1;
    }
    auto labelWriter = itk::ImageFileWriter<LabelImageType>::New();
    labelWriter->SetInput(sparse);
    labelWriter->SetFileName(outputDirectory + "/sparse-labels.nii.gz");
    itk::ImageFileIntegrity::Write(labelWriter.GetPointer());
    labelWriter->SetInput(fill->GetOutput());
    labelWriter->SetFileName(outputDirectory + "/filled-labels.nii.gz");
    itk::ImageFileIntegrity::Write(labelWriter.GetPointer());
    const double fraction = static_cast<double>(agree) / total;
    std::cout << "voronoi fill of 1-in-36 sparse tissue labels: " << 100 * fraction << " % of " << total
              << " voxels get their true tissue\n";
    ok = ok && fraction > 0.9;
    // 4. Fit the generic model to ED and ES: affine ICP from the phantom's axes, then local deformation.
    double fitted[2] = { 0.0, 0.0 };
    for (const int es : { 0, 1 })
    {
      const double phase = es ? phantom->GetEndSystolicPhase() : 0.0;
      source->SetPhase(phase);
      source->Update();
      using RegistrationType = itk::SymmetricAffineICPRegistration<FrameType>;
      using DeformType = itk::TensorMassDeformableMeshFilter<FrameType>;
      using SearchType = RegistrationType::SearchType;
      // Bright blood: the endocardium rises from myocardium into blood; the model's side is myocardium.
      SearchType::SurfaceParameters endo, epi;
      const double                  myocardium = source->GetTissueIntensity(itk::CardiacPhantom::Tissue::LVMyocardium);
      const double                  blood = source->GetTissueIntensity(itk::CardiacPhantom::Tissue::LVCavity);
      endo.GradientSign = +1;
      endo.InsideMinimum = epi.InsideMinimum = 0.5 * myocardium;
      endo.InsideMaximum = epi.InsideMaximum = 0.5 * (myocardium + blood);
      endo.GradientThreshold = 100.0;
      epi.GradientThreshold = 40.0;
      endo.Extent = epi.Extent = 20.0;
      auto registration = RegistrationType::New();
      registration->SetInput(model);
      registration->SetImage(source->GetOutput());
      registration->SetInitialTransform(
        RegistrationType::ComputeAxisAlignment(model, phantom->GetCenter(), phantom->GetLongAxis()));
      registration->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::EndocardiumLV, endo);
      registration->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::Epicardium, epi);
      auto deform = DeformType::New();
      deform->SetInput(registration->GetOutput());
      deform->SetImage(source->GetOutput());
      endo.Extent = epi.Extent = 8.0;
      deform->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::EndocardiumLV, endo);
      deform->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::Epicardium, epi);
      // Soft, as the paper fits a generic model to a patient ("small Lame constants"): the weight is relative to
      // the local stiffness.
      deform->SetExternalWeight(0.1);
      deform->SetDamping(1.0);
      deform->SetMaximumNumberOfIterations(800);
      auto fitWriter = itk::BiomechanicalModelFileWriter::New();
      fitWriter->SetInput(deform->GetOutput());
      fitWriter->SetFileName(outputDirectory + (es ? "/fitted-es.vtu" : "/fitted-ed.vtu"));
      fitWriter->Write();
      fitted[es] =
        itk::VentricularFunction::CavityVolume(deform->GetOutput(), itk::TetrahedralMeshTopology(deform->GetOutput()));
      const double exact = phantom->GetCavityVolume(phase);
      std::cout << (es ? "ES" : "ED") << " fit: cavity " << fitted[es] / 1000 << " mL (exact " << exact / 1000
                << " mL, error " << 100 * (fitted[es] / exact - 1) << " %), " << registration->GetTotalIterations()
                << " ICP iterations, " << deform->GetNumberOfIterations() << " deformation steps\n";
      if (!es)
      {
        ok = ok && std::abs(fitted[es] / exact - 1) < 0.05; // validated: ED within 5 %
      }
    }
    // ES is fitted here directly from the generic model, whose wall cannot thicken under the affine stage; the
    // paper tracks it from the ED fit instead (section 5, TemporalMeshTracker, as CardiacMotionAnalysis does), so this
    // EF is reported, not checked.
    const double ef = (fitted[0] - fitted[1]) / fitted[0];
    std::cout << "ejection fraction from the two independent fits: " << ef << " (exact "
              << phantom->GetTrueEjectionFraction() << ")\n";
    std::cout
      << "written: " << outputDirectory
      << "/{model.vtu,ed.nii.gz,es.nii.gz,sparse-labels.nii.gz,filled-labels.nii.gz,fitted-ed.vtu,fitted-es.vtu}\n";
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  std::cout << (ok ? "demo: all checks passed" : "demo: a check FAILED") << std::endl;
  return ok ? 0 : 1;
}
