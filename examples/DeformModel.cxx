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
// DeformModel: local deformation of a tetrahedral model (.vtu/.vtk, e.g. the output of RegisterModel) in a 3D
// image with the tensor-mass deformable model of section 3.3; writes the fitted model with the per-vertex
// "Displacement" array.

#include "dbmExampleOptions.h"
#include "dbmStudyIO.h"
#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkTensorMassDeformableMeshFilter.h"

#include "itkImageFileReader.h"

#include <cstdlib>
#include <iostream>

namespace
{
using ImageType = itk::Image<float, 3>;
using FilterType = itk::TensorMassDeformableMeshFilter<ImageType>;
using SearchType = FilterType::SearchType;

void
Usage(const char * name)
{
  std::cout
    << "Usage: " << name << " model.vtu IMAGE fitted.vtu [options]\n"
    << "IMAGE: a 3D image, or a cine DICOM folder or 4D image with --phase\n"
    << dbm_example::BoundaryOptionsHelp << "  (default extent 8 mm)\n"
    << "Mechanics:\n"
    << "  --young E --poisson NU   isotropic material (default 1, 0.3; only ratios to the weight matter)\n"
    << "  --weight W               external force weight relative to the local stiffness (default 0.03)\n"
    << "  --damping D              damping (default 1)\n"
    << "  --phase N          phase of a cine DICOM folder or 4D image given as the image (required then)\n"
    << "  --iterations N           maximum steps (default 400)\n"
    << "  (from a cine study with no boundary option, the criteria are measured from the study)\n"
    << "  --tolerance T            stop when the mean vertex motion in a step falls below T mm (default 0.001)\n"
    << "  --no-preconditioning     plain explicit scheme under the Courant limit\n"
    << "  --fix-base               keep the basal vertices at their rest position\n";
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
  if (argc < 4)
  {
    Usage(argv[0]);
    return 1;
  }
  auto                          filter = FilterType::New();
  SearchType::SurfaceParameters endo, epi;
  endo.Extent = epi.Extent = 8.0;
  endo.GradientSign = +1;
  double young = 1.0, poisson = 0.3;
  bool   fixBase = false;
  filter->SetExternalWeight(0.03);
  filter->SetDamping(1.0);
  filter->SetMaximumNumberOfIterations(400);
  int    phase = -1;
  bool   boundaryGiven = false;
  double minimumWall = -1.0;
  for (int i = 4; i < argc; ++i)
  {
    const std::string option = argv[i];
    const auto        need = [&](int n) { dbm_example::RequireValues(argc, argv, i, n); };
    if (dbm_example::ParseBoundaryOption(argc, argv, i, endo, epi, minimumWall))
    {
      boundaryGiven = boundaryGiven || (option != "--modality" && option != "--minimum-wall");
      continue;
    }
    if (option == "--young")
    {
      need(1);
      young = dbm_example::ParseNumber(option, argv[++i], 1e-12, 1e12);
    }
    else if (option == "--poisson")
    {
      need(1);
      poisson = dbm_example::ParseNumber(option, argv[++i], -0.99, 0.499);
    }
    else if (option == "--weight")
    {
      need(1);
      filter->SetExternalWeight(dbm_example::ParseNumber(option, argv[++i], 0.0, 1e3));
    }
    else if (option == "--damping")
    {
      need(1);
      filter->SetDamping(dbm_example::ParseNumber(option, argv[++i], 0.0, 1e3));
    }
    else if (option == "--phase")
    {
      need(1);
      phase = static_cast<int>(dbm_example::ParseCount(option, argv[++i], 0, 100000));
    }
    else if (option == "--iterations")
    {
      need(1);
      filter->SetMaximumNumberOfIterations(dbm_example::ParseCount(option, argv[++i], 1, 10000000));
    }
    else if (option == "--tolerance")
    {
      need(1);
      filter->SetConvergenceTolerance(dbm_example::ParseNumber(option, argv[++i], 0.0, 100.0));
    }
    else if (option == "--no-preconditioning")
      filter->PreconditioningOff();
    else if (option == "--fix-base")
      fixBase = true;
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
    filter->SetInput(modelReader->GetOutput());
    filter->SetImage(image);
    filter->SetMaterials({ FilterType::Material::Isotropic(young, poisson) });
    filter->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::EndocardiumLV, endo);
    filter->GetModifiableBoundarySearch()->SetSurfaceParameters(SearchType::SurfaceClass::Epicardium, epi);
    // From a cine study with no boundary option, the criteria come from its measured blood and myocardium levels.
    if (!boundaryGiven && dbm_example::IsStudy(argv[2]))
      dbm_example::MeasureStudy(argv[2], dbm_example::OptionValue(argc, argv, "--modality", "bright"))
        ->ConfigureBoundarySearch(filter->GetModifiableBoundarySearch(), endo.Extent);
    if (minimumWall >= 0.0)
      filter->GetModifiableBoundarySearch()->SetMinimumWallThickness(minimumWall);
    if (fixBase)
    {
      std::vector<itk::IdentifierType> base;
      for (itk::IdentifierType v = 0; v < modelReader->GetOutput()->GetNumberOfPoints(); ++v)
        if (modelReader->GetOutput()->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::Base))
          base.push_back(v);
      filter->SetFixedVertices(base);
    }
    filter->Update();
    auto writer = itk::BiomechanicalModelFileWriter::New();
    writer->SetInput(filter->GetOutput());
    writer->SetFileName(argv[3]);
    writer->Write();
    std::cout << "written " << argv[3] << " after " << filter->GetNumberOfIterations() << " steps (last largest motion "
              << filter->GetLastMaximumMotion() << " mm)\n";
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
