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
// FillLabels: exact nearest-label (Voronoi) fill of a 3D label image with VoronoiLabelFill (section 4.1.1).

#include "dbmExampleOptions.h"
#include "itkVoronoiLabelFill.h"

#include "itkImageFileReader.h"
#include "itkImageFileIntegrity.h"
#include "itkImageFileWriter.h"

#include <cstdlib>
#include <cstring>
#include <iostream>

namespace
{
void
Usage(const char * name)
{
  std::cout << "Usage: " << name << " labels.nii.gz filled.nii.gz [options]\n"
            << "  Gives every background voxel of a 3D label image the label of the nearest labelled voxel\n"
            << "  (exact Euclidean distance in mm, voxel spacing taken into account).\n"
            << "Options:\n"
            << "  --background V     label value meaning 'no label' (default 0)\n"
            << "  --mask FILE        fill only where this image (same grid) is non-zero\n"
            << "  --max-distance D   leave voxels farther than D mm from every label as background\n"
            << "  --distance FILE    also write the distance map (mm, float)\n"
            << "Any ITK image format: .nii/.nii.gz, .mha/.mhd, .nrrd, ...\n";
}
} // namespace

int
main(int argc, char * argv[])
{
  if (argc >= 2 && std::strcmp(argv[1], "--help") == 0)
  {
    Usage(argv[0]);
    return 0;
  }
  if (argc < 3)
  {
    Usage(argv[0]);
    return 1;
  }
  using LabelImageType = itk::Image<int, 3>;
  using FilterType = itk::VoronoiLabelFill<LabelImageType>;
  auto        filter = FilterType::New();
  std::string distanceFile;
  std::string maskFile;
  for (int i = 3; i < argc; ++i)
  {
    const std::string option = argv[i];
    if (i + 1 >= argc)
    {
      std::cerr << "option " << option << " needs a value\n";
      return 1;
    }
    const char * value = argv[++i];
    if (option == "--background")
    {
      filter->SetBackgroundValue(
        static_cast<int>(dbm_example::ParseNumber(option, value, -2147483648.0, 2147483647.0)));
    }
    else if (option == "--mask")
    {
      maskFile = value;
    }
    else if (option == "--max-distance")
    {
      filter->SetMaximumDistance(dbm_example::ParseNumber(option, value, 0.0, 1e9));
    }
    else if (option == "--distance")
    {
      distanceFile = value;
    }
    else
    {
      std::cerr << "unknown option " << option << "\n";
      Usage(argv[0]);
      return 1;
    }
  }
  try
  {
    itk::ImageFileIntegrity::CheckReadable(argv[1]);
    auto reader = itk::ImageFileReader<LabelImageType>::New();
    reader->SetFileName(argv[1]);
    filter->SetInput(reader->GetOutput());
    // The mask's reader lives as long as the pipeline: its output alone cannot update itself.
    auto maskReader = itk::ImageFileReader<FilterType::MaskImageType>::New();
    if (!maskFile.empty())
    {
      itk::ImageFileIntegrity::CheckReadable(maskFile);
      maskReader->SetFileName(maskFile);
      filter->SetMaskImage(maskReader->GetOutput());
    }
    auto writer = itk::ImageFileWriter<LabelImageType>::New();
    writer->SetInput(filter->GetOutput());
    writer->SetFileName(argv[2]);
    itk::ImageFileIntegrity::Write(writer.GetPointer());
    if (!distanceFile.empty())
    {
      auto distanceWriter = itk::ImageFileWriter<FilterType::DistanceImageType>::New();
      distanceWriter->SetInput(filter->GetDistanceMap());
      distanceWriter->SetFileName(distanceFile);
      itk::ImageFileIntegrity::Write(distanceWriter.GetPointer());
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
