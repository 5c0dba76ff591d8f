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
// ModelInfo: summary of a tetrahedral model file (size, volume, element quality, surface, arrays), and
// optionally the same model written to another file (e.g. legacy .vtk to .vtu).

#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"
#include "itkVentricularFunction.h"

#include <cstring>
#include <iostream>
#include <limits>

namespace
{
void
Usage(const char * name)
{
  std::cout << "Usage: " << name << " model.vtu [--output converted.vtk]\n"
            << "  Prints vertex and tetrahedron counts, total volume, the smallest radius ratio and dihedral\n"
            << "  angle, the boundary surface, and every named array of a tetrahedral model (.vtu or .vtk).\n"
            << "  Coordinates are taken as mm: volumes are in mm^3 and mL. A model with an LV endocardium and a\n"
            << "  base (SurfaceTag) also gets its LV cavity volume (closed by the basal cap) and myocardial mass.\n"
            << "  --output FILE   also write the model to FILE (.vtu or .vtk), every array kept\n";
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
  std::string output;
  for (int i = 2; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--output") == 0 && i + 1 < argc)
    {
      output = argv[++i];
    }
    else
    {
      std::cerr << "unknown option '" << argv[i] << "'\n";
      Usage(argv[0]);
      return 1;
    }
  }
  try
  {
    auto reader = itk::BiomechanicalModelFileReader::New();
    reader->SetFileName(argv[1]);
    reader->Update();
    const itk::BiomechanicalModel *    model = reader->GetOutput();
    const auto                         positions = itk::TetrahedralMeshTopology::GetPositions(model);
    const itk::TetrahedralMeshTopology topology(model);
    double                             volume = 0.0;
    double                             minRatio = std::numeric_limits<double>::max();
    double                             minAngle = 180.0;
    for (const auto & t : topology.GetTetrahedra())
    {
      const auto & a = positions[t[0]];
      const auto & b = positions[t[1]];
      const auto & c = positions[t[2]];
      const auto & d = positions[t[3]];
      volume += itk::TetrahedronGeometry::SignedVolume(a, b, c, d);
      minRatio = std::min(minRatio, itk::TetrahedronGeometry::RadiusRatio(a, b, c, d));
      minAngle = std::min(minAngle, itk::TetrahedronGeometry::MinimumDihedralAngle(a, b, c, d));
    }
    std::cout << "vertices: " << model->GetNumberOfPoints() << "\n"
              << "tetrahedra: " << model->GetNumberOfCells() << "\n"
              << "volume: " << volume << " mm^3 (" << volume / 1000.0 << " mL)\n"
              << "smallest radius ratio: " << minRatio << "\n"
              << "smallest dihedral angle (deg): " << minAngle << "\n"
              << "boundary triangles: " << topology.GetBoundaryTriangles().size() << "\n"
              << "surface vertices: " << topology.GetSurfaceVertices().size() << "\n";
    bool endocardium = false, base = false;
    if (model->HasPointArray(itk::BiomechanicalModel::SurfaceTagName))
    {
      for (itk::SizeValueType i = 0; i < model->GetNumberOfPoints(); ++i)
      {
        const int tag = model->GetSurfaceTag(i);
        endocardium = endocardium || (tag & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV));
        base = base || (tag & static_cast<int>(itk::SurfaceTagFlag::Base));
      }
    }
    if (endocardium && base)
    {
      std::cout << "LV cavity volume: " << itk::VentricularFunction::CavityVolume(model, topology) / 1000.0 << " mL\n"
                << "myocardial mass: " << itk::VentricularFunction::MyocardialMass(model) << " g (density "
                << itk::VentricularFunction::MyocardialDensity << " g/mL)\n";
    }
    for (const auto & a : model->GetPointArrays())
    {
      std::cout << "point array: " << a.first << " (" << a.second.NumberOfComponents << " components)\n";
    }
    for (const auto & a : model->GetCellArrays())
    {
      std::cout << "cell array: " << a.first << " (" << a.second.NumberOfComponents << " components)\n";
    }
    if (!output.empty())
    {
      auto writer = itk::BiomechanicalModelFileWriter::New();
      writer->SetInput(model);
      writer->SetFileName(output);
      writer->Write();
      std::cout << "written: " << output << "\n";
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
