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
// RegisterModel: rigid -> similarity -> affine registration of a tetrahedral model (.vtu/.vtk) to a 3D image
// with the symmetric ICP of section 3.2; writes the transformed model and the transform (ITK .tfm file).

#include "dbmExampleOptions.h"
#include "dbmStudyIO.h"
#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkSymmetricAffineICPRegistration.h"

#include "itkCommand.h"
#include "itkImageFileReader.h"
#include "itkTransformFileWriter.h"

#include <cstdlib>
#include <iostream>

namespace
{
using ImageType = itk::Image<float, 3>;
using RegistrationType = itk::SymmetricAffineICPRegistration<ImageType>;
using SearchType = RegistrationType::SearchType;

void
Usage(const char * name)
{
  std::cout
    << "Usage: " << name << " model.vtu IMAGE registered.vtu transform.tfm [options]\n"
    << "IMAGE: a 3D image, or a cine DICOM folder or 4D image with --phase\n"
    << dbm_example::BoundaryOptionsHelp << "  (default extent 20 mm)\n"
    << "Registration:\n"
    << "  --criterion C         symmetric (default) or leastsquares\n"
    << "  --final-stage S       rigid, similarity or affine (default)\n"
    << "  --centre X Y Z --axis AX AY AZ\n"
    << "                        start by putting the model's centroid on the point and its long axis on the axis\n"
    << "  --phase N       phase of a cine DICOM folder or 4D image given as the image (required then)\n"
    << "  --iterations N        maximum iterations per stage (default 50)\n"
    << "From a cine study (a DICOM folder or a 4D image, with --phase) the boundary criteria and the start pose\n"
    << "that are not given are measured from the study (LeftVentricleInitializer: the model's cavity onto the LV's).\n"
    << "--centre is where the model's vertex centroid goes (mm), --axis the long axis from the apex to the base.\n";
}
} // namespace

int
main(int argc, char * argv[])
{
  if (argc >= 2 && std::string(argv[1]) == "--help")
  {
    Usage(argv[0]);
    return 0;
  }
  if (argc < 5)
  {
    Usage(argv[0]);
    return 1;
  }
  auto                          registration = RegistrationType::New();
  SearchType::SurfaceParameters endo, epi;
  endo.Extent = epi.Extent = 20.0;
  endo.GradientSign = +1;
  bool                   align = false;
  itk::Point<double, 3>  centre;
  itk::Vector<double, 3> axis;
  int                    phase = -1;
  bool                   boundaryGiven = false;
  double                 minimumWall = -1.0;
  for (int i = 5; i < argc; ++i)
  {
    const std::string option = argv[i];
    const auto        need = [&](int n) { dbm_example::RequireValues(argc, argv, i, n); };
    if (dbm_example::ParseBoundaryOption(argc, argv, i, endo, epi, minimumWall))
    {
      boundaryGiven = boundaryGiven || (option != "--modality" && option != "--minimum-wall");
      continue;
    }
    if (option == "--criterion")
    {
      need(1);
      const unsigned int c = dbm_example::ParseChoice(option, argv[++i], { "symmetric", "leastsquares" });
      registration->SetCriterion(c == 1 ? RegistrationType::CriterionType::LeastSquares
                                        : RegistrationType::CriterionType::Symmetric);
    }
    else if (option == "--final-stage")
    {
      need(1);
      const unsigned int s = dbm_example::ParseChoice(option, argv[++i], { "rigid", "similarity", "affine" });
      registration->SetFinalStage(s == 0   ? RegistrationType::StageType::Rigid
                                  : s == 1 ? RegistrationType::StageType::Similarity
                                           : RegistrationType::StageType::Affine);
    }
    else if (option == "--centre")
    {
      need(3);
      for (unsigned int d = 0; d < 3; ++d)
        centre[d] = dbm_example::ParseNumber(option, argv[++i], -1e6, 1e6);
      align = true;
    }
    else if (option == "--axis")
    {
      need(3);
      for (unsigned int d = 0; d < 3; ++d)
        axis[d] = dbm_example::ParseNumber(option, argv[++i], -1e6, 1e6);
    }
    else if (option == "--phase")
    {
      need(1);
      phase = static_cast<int>(dbm_example::ParseCount(option, argv[++i], 0, 100000));
    }
    else if (option == "--iterations")
    {
      need(1);
      registration->SetMaximumIterationsPerStage(dbm_example::ParseCount(option, argv[++i], 1, 100000));
    }
    else
    {
      std::cerr << "unknown option " << option << " (see --help)\n";
      return 1;
    }
  }
  try
  {
    auto modelReader = itk::BiomechanicalModelFileReader::New();
    modelReader->SetFileName(argv[1]);
    modelReader->Update();
    const auto image = dbm_example::ReadFrame(argv[2], phase);
    registration->SetInput(modelReader->GetOutput());
    registration->SetImage(image);
    registration->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::EndocardiumLV, endo);
    registration->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::Epicardium, epi);
    // From a cine study, what the user did not give is measured (LeftVentricleInitializer): the boundary
    // criteria from the blood and myocardium levels, the start pose from the LV's centre and axis.
    dbm_example::InitializerType::Pointer initializer;
    if ((!boundaryGiven || !align) && dbm_example::IsStudy(argv[2]))
      initializer = dbm_example::MeasureStudy(argv[2], dbm_example::OptionValue(argc, argv, "--modality", "bright"));
    if (initializer && !boundaryGiven)
      initializer->ConfigureBoundarySearch(registration->GetModifiableBoundarySearch(), endo.Extent);
    if (minimumWall >= 0.0)
      registration->GetModifiableBoundarySearch()->SetMinimumWallThickness(minimumWall);
    if (align)
    {
      if (!(axis.GetNorm() > 0.0))
      {
        std::cerr << "--centre needs --axis\n";
        return 1;
      }
      registration->SetInitialTransform(RegistrationType::ComputeAxisAlignment(modelReader->GetOutput(), centre, axis));
    }
    else if (initializer)
      registration->SetInitialTransform(initializer->ComputeInitialTransform(modelReader->GetOutput()));
    // The filter invokes its events as a non-const object, so the command's non-const callback is the one called.
    auto progress = itk::CStyleCommand::New();
    progress->SetCallback([](itk::Object * caller, const itk::EventObject &, void *) {
      const auto * r = static_cast<const RegistrationType *>(caller);
      const char * stage[3] = { "rigid", "similarity", "affine" };
      std::cout << stage[static_cast<int>(r->GetCurrentStage())] << " " << r->GetCurrentIteration() << ": "
                << r->GetNumberOfMatches() << " matches, mean distance " << r->GetMeanMatchDistance() << " mm\n";
    });
    registration->AddObserver(itk::IterationEvent(), progress);
    registration->Update();

    auto modelWriter = itk::BiomechanicalModelFileWriter::New();
    modelWriter->SetInput(registration->GetOutput());
    modelWriter->SetFileName(argv[3]);
    modelWriter->Write();
    auto transformWriter = itk::TransformFileWriterTemplate<double>::New();
    transformWriter->SetInput(registration->GetTransform());
    transformWriter->SetFileName(argv[4]);
    transformWriter->Update();
    std::cout << "written " << argv[3] << " and " << argv[4] << " after " << registration->GetTotalIterations()
              << " iterations\n";
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
