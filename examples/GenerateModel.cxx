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
// GenerateModel: the generic left-ventricular model (LeftVentricleModelSource, section 2) with its geometry
// and mesh resolution as options, written as a .vtu or legacy .vtk file with every attribute.

#include "dbmExampleOptions.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkLeftVentricleModelSource.h"

#include <cstring>
#include <iostream>

namespace
{
void
Usage(const char * name)
{
  std::cout << "Usage: " << name << " model.vtu [options]\n"
            << "  Writes the generic LV model: a truncated prolate-spheroid wall (mm, long axis +z, apex towards -z)\n"
            << "  meshed with tetrahedra, with its 17 AHA segments (RegionLabel), fibre directions (FibreDirection,\n"
            << "  VertexFibreDirection), surface tags and MaterialId. Prints its size and its exact volumes.\n"
            << "Geometry:\n"
            << "  --endocardium RS RL   endocardial short and long radius, mm (default 25 50)\n"
            << "  --epicardium RS RL    epicardial short and long radius, mm (default 35 60)\n"
            << "  --base-height Z       height of the base plane, mm (default 30)\n"
            << "  --helix ENDO EPI      fibre helix angle at the endocardium and the epicardium, deg (default 60 -60)\n"
            << "  --zoning Z            aha (the 17 segments, default) or levels (basal, mid, apical, apex)\n"
            << "Mesh:\n"
            << "  --cells L C T         cells along the long axis, around it and through the wall (default 24 24 3;\n"
            << "                        each cell is six tetrahedra)\n"
            << "  --subdivision S       kuhn (the same split in every cell, default) or reflected (mirrored in every\n"
            << "                        other sector: mirror-symmetric, no twist under a radial load)\n";
}
} // namespace

int
main(int argc, char * argv[])
{
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0)
  {
    Usage(argv[0]);
    return argc < 2 ? 1 : 0;
  }
  using dbm_example::ParseCount;
  using dbm_example::ParseNumber;
  auto source = itk::LeftVentricleModelSource::New();
  for (int i = 2; i < argc; ++i)
  {
    const std::string option = argv[i];
    if (option == "--endocardium" || option == "--epicardium")
    {
      dbm_example::RequireValues(argc, argv, i, 2);
      const double rs = ParseNumber(option, argv[i + 1], 1e-3, 1e4);
      const double rl = ParseNumber(option, argv[i + 2], 1e-3, 1e4);
      if (option == "--endocardium")
      {
        source->SetEndocardialShortRadius(rs);
        source->SetEndocardialLongRadius(rl);
      }
      else
      {
        source->SetEpicardialShortRadius(rs);
        source->SetEpicardialLongRadius(rl);
      }
      i += 2;
    }
    else if (option == "--base-height")
    {
      dbm_example::RequireValues(argc, argv, i, 1);
      source->SetBaseHeight(ParseNumber(option, argv[++i], -1e4, 1e4));
    }
    else if (option == "--helix")
    {
      dbm_example::RequireValues(argc, argv, i, 2);
      source->SetEndocardialHelixAngle(ParseNumber(option, argv[i + 1], -90.0, 90.0));
      source->SetEpicardialHelixAngle(ParseNumber(option, argv[i + 2], -90.0, 90.0));
      i += 2;
    }
    else if (option == "--zoning")
    {
      dbm_example::RequireValues(argc, argv, i, 1);
      source->SetZoning(dbm_example::ParseChoice(option, argv[++i], { "aha", "levels" }) == 0
                          ? itk::LeftVentricleModelSource::ZoningType::AHA17
                          : itk::LeftVentricleModelSource::ZoningType::Levels);
    }
    else if (option == "--subdivision")
    {
      dbm_example::RequireValues(argc, argv, i, 1);
      source->SetSubdivision(dbm_example::ParseSubdivision(option, argv[++i]));
    }
    else if (option == "--cells")
    {
      dbm_example::RequireValues(argc, argv, i, 3);
      source->SetNumberOfLongitudinalLayers(ParseCount(option, argv[i + 1], 1, 1000));
      source->SetNumberOfCircumferentialSectors(ParseCount(option, argv[i + 2], 3, 1000));
      source->SetNumberOfTransmuralLayers(ParseCount(option, argv[i + 3], 1, 1000));
      i += 3;
    }
    else
    {
      std::cerr << "unknown option '" << option << "'\n";
      Usage(argv[0]);
      dbm_example::ExitOnBadOption();
    }
  }
  try
  {
    auto writer = itk::BiomechanicalModelFileWriter::New();
    writer->SetInput(source->GetOutput());
    writer->SetFileName(argv[1]);
    writer->Update();
    const itk::BiomechanicalModel * model = source->GetOutput();
    std::cout << "vertices: " << model->GetNumberOfPoints() << "\ntetrahedra: " << model->GetNumberOfCells()
              << "\nexact cavity volume: " << source->GetAnalyticCavityVolume() / 1000.0
              << " mL\nexact myocardium volume: " << source->GetAnalyticMyocardiumVolume() / 1000.0
              << " mL\nwritten: " << argv[1] << std::endl;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "GenerateModel: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
