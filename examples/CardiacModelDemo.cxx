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
// CardiacModelDemo: the README's main job, on built-in data only. It grows as the stages land; today it
//  1. builds a block model of tetrahedra (a 4 x 4 x 2 grid of cubes, 6 tetrahedra each), with a region
//     label per tetrahedron, and writes it as a .vtu that ParaView opens with its arrays named;
//  2. makes a sparse label image (one labelled voxel per region, 64^3 at 1.5 x 1.5 x 4 mm) and fills it
//     with the exact Voronoi fill of section 4.1.1, writing the dense label image and its distance map;
//  3. prints what it computed and checks it against the exact values it knows (model volume, label count).

#include "itkBiomechanicalModelFileWriter.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"
#include "itkVoronoiLabelFill.h"

#include "itkImageFileWriter.h"
#include "itkMetaImageIOFactory.h"
#include "itksys/SystemTools.hxx"

#include <cmath>
#include <cstring>
#include <iostream>
#include <map>

int
main(int argc, char * argv[])
{
  std::string outputDirectory = "demo-output";
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--help") == 0)
    {
      std::cout << "Usage: " << argv[0] << " [--output-dir DIR]\n"
                << "  Runs the module's stages on built-in data and writes model.vtu, labels.mha,\n"
                << "  filled-labels.mha and distance.mha to DIR (default demo-output).\n";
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
  itk::MetaImageIOFactory::RegisterOneFactory();
  itksys::SystemTools::MakeDirectory(outputDirectory);
  try
  {
    // 1. Block model: cubes of 12 mm, Kuhn-split into 6 positively oriented tetrahedra.
    const unsigned int                                            nx = 4, ny = 4, nz = 2;
    const double                                                  h = 12.0;
    std::vector<itk::BiomechanicalModel::PointType>               points;
    std::vector<itk::BiomechanicalModel::TetrahedronConnectivity> tets;
    const auto id = [&](unsigned int i, unsigned int j, unsigned int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
    for (unsigned int k = 0; k <= nz; ++k)
      for (unsigned int j = 0; j <= ny; ++j)
        for (unsigned int i = 0; i <= nx; ++i)
        {
          itk::BiomechanicalModel::PointType p;
          p[0] = 20.0 + h * i;
          p[1] = 20.0 + h * j;
          p[2] = 40.0 + h * k;
          points.push_back(p);
        }
    const unsigned int kuhn[6][4] = { { 0, 1, 3, 7 }, { 0, 3, 2, 7 }, { 0, 2, 6, 7 },
                                      { 0, 6, 4, 7 }, { 0, 4, 5, 7 }, { 0, 5, 1, 7 } };
    for (unsigned int k = 0; k < nz; ++k)
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
        {
          itk::IdentifierType corner[8];
          for (unsigned int c = 0; c < 8; ++c)
          {
            corner[c] = id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          }
          for (const auto & t : kuhn)
          {
            tets.push_back({ corner[t[0]], corner[t[1]], corner[t[2]], corner[t[3]] });
          }
        }
    auto model = itk::BiomechanicalModel::New();
    model->SetGeometry(points, tets);
    model->InitializeStandardAttributes();
    for (itk::IdentifierType c = 0; c < tets.size(); ++c)
    {
      model->SetRegionLabel(c, static_cast<int>(c / 6 % 17) + 1); // one label per cube, 1..17
    }
    const itk::TetrahedralMeshTopology topology(model);
    double                             volume = 0.0;
    for (const auto & t : tets)
    {
      volume += itk::TetrahedronGeometry::SignedVolume(points[t[0]], points[t[1]], points[t[2]], points[t[3]]);
    }
    auto modelWriter = itk::BiomechanicalModelFileWriter::New();
    modelWriter->SetInput(model);
    modelWriter->SetFileName(outputDirectory + "/model.vtu");
    modelWriter->Write();
    const double exactVolume = nx * ny * nz * h * h * h;
    std::cout << "model: " << points.size() << " vertices, " << tets.size() << " tetrahedra, "
              << topology.GetBoundaryTriangles().size() << " boundary triangles, volume " << volume << " mm^3 (exact "
              << exactVolume << ")\n";

    // 2. Sparse labels -> exact Voronoi fill.
    using LabelImageType = itk::Image<unsigned char, 3>;
    auto labels = LabelImageType::New();
    labels->SetRegions(itk::Size<3>{ { 64, 64, 64 } });
    LabelImageType::SpacingType spacing;
    spacing[0] = 1.5;
    spacing[1] = 1.5;
    spacing[2] = 4.0;
    labels->SetSpacing(spacing);
    labels->Allocate(true);
    for (unsigned int r = 0; r < 17; ++r)
    {
      // Seeds on a spiral through the volume.
      const double                    a = 2.0 * 3.14159265358979 * r / 17.0;
      const LabelImageType::IndexType idx = { { static_cast<long>(32 + 24 * std::cos(a)),
                                                static_cast<long>(32 + 24 * std::sin(a)),
                                                static_cast<long>(4 + 3 * r) } };
      labels->SetPixel(idx, static_cast<unsigned char>(r + 1));
    }
    auto fill = itk::VoronoiLabelFill<LabelImageType>::New();
    fill->SetInput(labels);
    fill->Update();
    std::map<int, unsigned long> counts;
    const LabelImageType *       filled = fill->GetOutput();
    for (itk::SizeValueType i = 0; i < filled->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    {
      ++counts[filled->GetBufferPointer()[i]];
    }
    float maximum = 0.0f;
    for (itk::SizeValueType i = 0; i < filled->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    {
      maximum = std::max(maximum, fill->GetDistanceMap()->GetBufferPointer()[i]);
    }
    auto labelWriter = itk::ImageFileWriter<LabelImageType>::New();
    labelWriter->SetInput(labels);
    labelWriter->SetFileName(outputDirectory + "/labels.mha");
    labelWriter->Update();
    labelWriter->SetInput(filled);
    labelWriter->SetFileName(outputDirectory + "/filled-labels.mha");
    labelWriter->Update();
    auto distanceWriter = itk::ImageFileWriter<itk::VoronoiLabelFill<LabelImageType>::DistanceImageType>::New();
    distanceWriter->SetInput(fill->GetDistanceMap());
    distanceWriter->SetFileName(outputDirectory + "/distance.mha");
    distanceWriter->Update();
    std::cout << "voronoi fill: " << counts.size() << " labels over "
              << filled->GetLargestPossibleRegion().GetNumberOfPixels()
              << " voxels, no background left: " << (counts.count(0) == 0 ? "yes" : "no") << ", farthest voxel "
              << maximum << " mm from its seed\n";
    std::cout << "written: " << outputDirectory << "/{model.vtu,labels.mha,filled-labels.mha,distance.mha}\n";
    const bool ok = std::abs(volume - exactVolume) < 1e-9 * exactVolume && counts.size() == 17 && counts.count(0) == 0;
    std::cout << (ok ? "demo: all checks passed" : "demo: a check FAILED") << std::endl;
    return ok ? 0 : 1;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
}
