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
// GeneratePhantom: writes a 4D cardiac phantom sequence (one file), its ground truth as CSV, and the generic
// left-ventricle model, for trying the module's stages on data whose answer is known exactly.

#include "dbmExampleOptions.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkLeftVentricleModelSource.h"

#include "itkImageFileIntegrity.h"
#include "itkImageFileWriter.h"
#include "itkMetaImageIOFactory.h"
#include "itkNiftiImageIOFactory.h"
#include "itksys/SystemTools.hxx"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace
{
using SequenceType = itk::Image<float, 4>;
using SourceType = itk::CardiacPhantomImageSource<SequenceType>;

void
Usage(const char * name)
{
  std::cout << "Usage: " << name << " [options]\n"
            << "Writes, into the output folder:\n"
            << "  phantom.<ext>       the 4D sequence (x, y, slice, frame; time step = cycle / frames, ms)\n"
            << "  ground-truth.csv    frame, phase, time (ms), exact LV cavity volume (mL), exact myocardium (mL)\n"
            << "  generic-model.vtu   the generic LV model (LeftVentricleModelSource defaults)\n"
            << "Options:\n"
            << "  --output-dir DIR    output folder (default phantom-output)\n"
            << "  --preset NAME       bffe (15 x 256x256x18, bright blood, default), blackblood (5 x 256x256x9),\n"
            << "                      spect (8 x 64^3); sets grid, modality and frames\n"
            << "  --modality NAME     override: bright, black, spect, labels (tissue label image)\n"
            << "  --frames N          override the number of frames\n"
            << "  --ef F              ejection fraction of the phantom (default 0.55)\n"
            << "  --noise NAME        none (default), gaussian, rician\n"
            << "  --snr S             signal-to-noise ratio of the noise (default 20)\n"
            << "  --shading A         long-axis intensity shading amplitude, e.g. 0.3 (default 0)\n"
            << "  --supersampling N   samples per voxel and axis for partial volume (default 2)\n"
            << "  --no-rv             no right ventricle;  --no-papillary  no papillary muscles\n"
            << "  --seed N            noise seed (default 2003)\n"
            << "  --format EXT        nii.gz (default), nii or mha\n";
}
} // namespace

int
main(int argc, char * argv[])
{
  auto        source = SourceType::New();
  std::string outputDirectory = "phantom-output";
  std::string format = "nii.gz";
  std::string modality, noise;
  int         frames = -1;
  for (int i = 1; i < argc; ++i)
  {
    const std::string option = argv[i];
    if (option == "--help")
    {
      Usage(argv[0]);
      return 0;
    }
    if (option == "--no-rv")
    {
      source->GetModifiablePhantom()->RightVentricleOff();
      continue;
    }
    if (option == "--no-papillary")
    {
      source->GetModifiablePhantom()->PapillaryMusclesOff();
      continue;
    }
    if (i + 1 >= argc)
    {
      std::cerr << "option " << option << " needs a value (see --help)\n";
      dbm_example::ExitOnBadOption(); // the source (and ITK's thread pool) exists already
    }
    const std::string value = argv[++i];
    if (option == "--output-dir")
      outputDirectory = value;
    else if (option == "--preset")
    {
      if (value == "bffe")
        source->SetGridPreset(SourceType::GridPresetType::BFFE256x256x18);
      else if (value == "blackblood")
        source->SetGridPreset(SourceType::GridPresetType::BlackBlood256x256x9);
      else if (value == "spect")
        source->SetGridPreset(SourceType::GridPresetType::SPECT64);
      else
      {
        std::cerr << "unknown preset '" << value << "' (bffe, blackblood, spect)\n";
        dbm_example::ExitOnBadOption(); // the source (and ITK's thread pool) exists already
      }
    }
    else if (option == "--modality")
      modality = value;
    else if (option == "--frames")
      frames = static_cast<int>(dbm_example::ParseCount(option, value.c_str(), 1, 1000));
    else if (option == "--ef")
      source->GetModifiablePhantom()->SetEjectionFraction(dbm_example::ParseNumber(option, value.c_str(), 0.01, 0.95));
    else if (option == "--noise")
      noise = value;
    else if (option == "--snr")
      source->SetSignalToNoiseRatio(dbm_example::ParseNumber(option, value.c_str(), 0.1, 1e6));
    else if (option == "--shading")
      source->SetShadingAmplitude(dbm_example::ParseNumber(option, value.c_str(), 0.0, 0.9));
    else if (option == "--supersampling")
      source->SetSupersampling(dbm_example::ParseCount(option, value.c_str(), 1, 8));
    else if (option == "--seed")
      source->SetSeed(dbm_example::ParseCount(option, value.c_str(), 0, 4000000000u));
    else if (option == "--format")
      format = value;
    else
    {
      std::cerr << "unknown option " << option << " (see --help)\n";
      dbm_example::ExitOnBadOption(); // the source (and ITK's thread pool) exists already
    }
  }
  // Presets set the modality and frames: apply the overrides after them.
  if (!modality.empty())
  {
    if (modality == "bright")
      source->SetModality(SourceType::ModalityType::BrightBloodMR);
    else if (modality == "black")
      source->SetModality(SourceType::ModalityType::BlackBloodMR);
    else if (modality == "spect")
      source->SetModality(SourceType::ModalityType::SPECT);
    else if (modality == "labels")
      source->SetModality(SourceType::ModalityType::TissueLabels);
    else
    {
      std::cerr << "unknown modality '" << modality << "' (bright, black, spect, labels)\n";
      dbm_example::ExitOnBadOption();
    }
  }
  if (frames > 0)
  {
    source->SetNumberOfFrames(static_cast<unsigned int>(frames));
  }
  if (!noise.empty())
  {
    if (noise == "none")
      source->SetNoise(SourceType::NoiseType::None);
    else if (noise == "gaussian")
      source->SetNoise(SourceType::NoiseType::Gaussian);
    else if (noise == "rician")
      source->SetNoise(SourceType::NoiseType::Rician);
    else
    {
      std::cerr << "unknown noise '" << noise << "' (none, gaussian, rician)\n";
      dbm_example::ExitOnBadOption();
    }
  }
  if (format != "nii.gz" && format != "nii" && format != "mha")
  {
    std::cerr << "unknown format '" << format << "' (nii.gz, nii, mha)\n";
    dbm_example::ExitOnBadOption();
  }
  itk::NiftiImageIOFactory::RegisterOneFactory();
  itk::MetaImageIOFactory::RegisterOneFactory();
  try
  {
    itksys::SystemTools::MakeDirectory(outputDirectory);
    auto writer = itk::ImageFileWriter<SequenceType>::New();
    writer->SetInput(source->GetOutput());
    writer->SetFileName(outputDirectory + "/phantom." + format);
    writer->UseCompressionOn();
    itk::ImageFileIntegrity::Write(writer.GetPointer());

    const itk::CardiacPhantom * phantom = source->GetModifiablePhantom();
    std::ofstream               csv((outputDirectory + "/ground-truth.csv").c_str());
    csv << "frame,phase,time_ms,lv_cavity_volume_ml,lv_myocardium_volume_ml\n" << std::setprecision(10);
    for (unsigned int f = 0; f < source->GetNumberOfFrames(); ++f)
    {
      const double phase = source->GetFramePhase(f);
      csv << f << "," << phase << "," << phase * phantom->GetCycleDuration() << ","
          << phantom->GetCavityVolume(phase) / 1000.0 << "," << phantom->GetMyocardiumVolume() / 1000.0 << "\n";
    }
    if (!csv)
    {
      itkGenericExceptionMacro("cannot write " << outputDirectory << "/ground-truth.csv");
    }

    auto model = itk::LeftVentricleModelSource::New();
    auto modelWriter = itk::BiomechanicalModelFileWriter::New();
    modelWriter->SetInput(model->GetOutput());
    modelWriter->SetFileName(outputDirectory + "/generic-model.vtu");
    modelWriter->Write();

    const auto size = source->GetOutput()->GetLargestPossibleRegion().GetSize();
    std::cout << "phantom: " << size[3] << " frames of " << size[0] << " x " << size[1] << " x " << size[2]
              << " voxels, EDV " << phantom->GetCavityVolume(0.0) / 1000.0 << " mL, ESV "
              << phantom->GetCavityVolume(phantom->GetEndSystolicPhase()) / 1000.0 << " mL (phase "
              << phantom->GetEndSystolicPhase() << "), EF " << phantom->GetTrueEjectionFraction() << "\n"
              << "written: " << outputDirectory << "/{phantom." << format << ",ground-truth.csv,generic-model.vtu}\n";
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
