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
// RasterizeModel: rasterizes a tetrahedral model (.vtu/.vtk) onto the grid of an image (a file, or one phase of
// a cine DICOM folder) and writes the tetrahedron-id image; optionally reads the image back into the model as a
// per-tetrahedron statistic (section 4) and writes the model with the new cell array.

#include "dbmExampleOptions.h"
#include "dbmStudyIO.h"
#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkImageToModelDataFilter.h"
#include "itkMeshToImageRasterizer.h"
#include "itkModelImageOverlap.h"

#include "itkImageFileIntegrity.h"
#include "itkImageFileWriter.h"

#include <iostream>

namespace
{
using ImageType = itk::Image<float, 3>;

void
Usage(const char * name)
{
  std::cout << "Usage: " << name << " model.vtu image ids.nii.gz [options]\n"
            << "  image: a 3D image file (.nii.gz, .mha, ...), or a cine DICOM folder or 4D image with --phase N.\n"
            << "  Writes ids.nii.gz: per voxel the id of the tetrahedron containing its centre, -1 outside.\n"
            << "Options:\n"
            << "  --coverage FILE       also write the fraction of each voxel inside the model (float)\n"
            << "  --paint ARRAY FILE    also write the model's cell array ARRAY (component 0) painted into voxels\n"
            << "  --statistic NAME      read the image into the model: mean, median, majority, count, vertex\n"
            << "  --weighted            volume-weighted statistic (exact voxel overlaps)\n"
            << "  --array NAME          name of the new array (default by statistic)\n"
            << "  --output-model FILE   where to write the model with the new array (default model-with-data.vtu)\n";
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
  std::string coverageFile, paintArray, paintFile, statistic, arrayName, outputModel = "model-with-data.vtu";
  bool        weighted = false;
  int         phase = -1;
  for (int i = 4; i < argc; ++i)
  {
    const std::string option = argv[i];
    if (option == "--weighted")
    {
      weighted = true;
    }
    else if (option == "--paint" && i + 2 < argc)
    {
      paintArray = argv[++i];
      paintFile = argv[++i];
    }
    else if (i + 1 < argc && option == "--phase")
      phase = static_cast<int>(dbm_example::ParseCount(option, argv[++i], 0, 100000));
    else if (i + 1 < argc && option == "--coverage")
      coverageFile = argv[++i];
    else if (i + 1 < argc && option == "--statistic")
      statistic = argv[++i];
    else if (i + 1 < argc && option == "--array")
      arrayName = argv[++i];
    else if (i + 1 < argc && option == "--output-model")
      outputModel = argv[++i];
    else
    {
      std::cerr << "unknown or incomplete option " << option << " (see --help)\n";
      return 1;
    }
  }
  try
  {
    auto modelReader = itk::BiomechanicalModelFileReader::New();
    modelReader->SetFileName(argv[1]);
    modelReader->Update();
    const auto image = dbm_example::ReadFrame(argv[2], phase);
    // The rasterizer fills a region the mesh does not reach with OutsideValue, as a streamed chunk must; for the
    // whole image that is a wrong image or a model not placed in its space.
    itk::ModelImageOverlap::Check(modelReader->GetOutput(), image.GetPointer(), "RasterizeModel");

    using IdImageType = itk::Image<int, 3>;
    auto rasterizer = itk::MeshToImageRasterizer<IdImageType>::New();
    rasterizer->SetInput(modelReader->GetOutput());
    rasterizer->SetReferenceImage(image);
    auto idWriter = itk::ImageFileWriter<IdImageType>::New();
    idWriter->SetInput(rasterizer->GetOutput());
    idWriter->SetFileName(argv[3]);
    itk::ImageFileIntegrity::Write(idWriter.GetPointer());
    itk::SizeValueType inside = 0;
    for (itk::SizeValueType v = 0; v < image->GetLargestPossibleRegion().GetNumberOfPixels(); ++v)
    {
      inside += rasterizer->GetOutput()->GetBufferPointer()[v] >= 0;
    }
    std::cout << "rasterized " << modelReader->GetOutput()->GetNumberOfCells() << " tetrahedra: " << inside
              << " voxel centres inside, written " << argv[3] << "\n";

    if (!coverageFile.empty() || !paintFile.empty())
    {
      using FloatRasterizer = itk::MeshToImageRasterizer<ImageType>;
      auto floatRasterizer = FloatRasterizer::New();
      floatRasterizer->SetInput(modelReader->GetOutput());
      floatRasterizer->SetReferenceImage(image);
      auto writer = itk::ImageFileWriter<ImageType>::New();
      writer->SetInput(floatRasterizer->GetOutput());
      if (!coverageFile.empty())
      {
        floatRasterizer->SetOutputMode(FloatRasterizer::OutputModeType::Coverage);
        writer->SetFileName(coverageFile);
        itk::ImageFileIntegrity::Write(writer.GetPointer());
      }
      if (!paintFile.empty())
      {
        floatRasterizer->SetOutputMode(FloatRasterizer::OutputModeType::CellValue);
        floatRasterizer->SetCellArrayName(paintArray);
        floatRasterizer->SetOutsideValue(0.0f);
        writer->SetFileName(paintFile);
        itk::ImageFileIntegrity::Write(writer.GetPointer());
      }
    }

    if (!statistic.empty())
    {
      using AssignType = itk::ImageToModelDataFilter<ImageType>;
      auto assign = AssignType::New();
      assign->SetInput(modelReader->GetOutput());
      assign->SetImage(image);
      assign->SetVolumeWeighted(weighted);
      assign->SetOutputArrayName(arrayName);
      if (statistic == "mean")
        assign->SetStatistic(AssignType::StatisticType::Mean);
      else if (statistic == "median")
        assign->SetStatistic(AssignType::StatisticType::Median);
      else if (statistic == "majority")
        assign->SetStatistic(AssignType::StatisticType::MajorityLabel);
      else if (statistic == "count")
        assign->SetStatistic(AssignType::StatisticType::Count);
      else if (statistic == "vertex")
        assign->SetStatistic(AssignType::StatisticType::VertexLinear);
      else
      {
        std::cerr << "unknown statistic '" << statistic << "' (mean, median, majority, count, vertex)\n";
        return 1;
      }
      auto writer = itk::BiomechanicalModelFileWriter::New();
      writer->SetInput(assign->GetOutput());
      writer->SetFileName(outputModel);
      writer->Write();
      std::cout << "array '" << assign->GetEffectiveOutputArrayName() << "' written to " << outputModel << "\n";
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
