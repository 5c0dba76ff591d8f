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
#ifndef dbmStudyIO_h
#define dbmStudyIO_h

// Input and output shared by CardiacMotionAnalysis and TrackModel: a 4D study from a cine DICOM folder or a 4D
// image file, and the files other tools read (volumes.csv, strain_aha.csv, models.pvd), with these names.

#include "dbmExampleOptions.h"
#include "itkBiomechanicalModelSeriesWriter.h"
#include "itkCardiacMotionAnalyzer.h"
#include "itkCineImageSeriesReader.h"
#include "itkLeftVentricleInitializer.h"
#include "itkImageFileIntegrity.h"
#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkSequenceFrameExtractor.h"
#include "itksys/SystemTools.hxx"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iomanip>
#include <string>

namespace dbm_example
{
using SequenceType = itk::Image<float, 4>;
using AnalyzerType = itk::CardiacMotionAnalyzer<SequenceType>;

/** A folder is read as a cine DICOM study (CineImageSeriesReader; series: a SeriesInstanceUID or empty), anything
 * else as a 4D image file. */
inline SequenceType::Pointer
ReadSequence(const std::string & input, const std::string & series, bool & fromDicom)
{
  SequenceType::Pointer sequence;
  fromDicom = itksys::SystemTools::FileIsDirectory(input);
  if (fromDicom)
  {
    auto reader = itk::CineImageSeriesReader<SequenceType>::New();
    reader->SetDirectory(input);
    if (!series.empty())
      reader->SetSeriesInstanceUID(series);
    reader->Update();
    sequence = reader->GetOutput();
  }
  else
  {
    if (!itksys::SystemTools::FileExists(input))
      itkGenericExceptionMacro("no file or folder " << input);
    itk::ImageFileIntegrity::CheckReadable(input);
    auto reader = itk::ImageFileReader<SequenceType>::New();
    reader->SetFileName(input);
    reader->Update();
    sequence = reader->GetOutput();
  }
  sequence->DisconnectPipeline();
  const auto size = sequence->GetLargestPossibleRegion().GetSize();
  if (size[3] < 2)
    itkGenericExceptionMacro("" << input << " holds " << size[3] << " frame(s); a cine study has at least 2");
  return sequence;
}

/** A 3D image for the single-frame tools: a 3D image file as it is, or phase `phase` of a cine DICOM folder or of
 * a 4D image file (phase < 0: not given, which is an error for a study of several phases, so that a 4D input
 * is never silently cut to its first frame). */
inline itk::Image<float, 3>::Pointer
ReadFrame(const std::string & input, int phase, const std::string & series = "")
{
  using FrameType = itk::Image<float, 3>;
  unsigned int dimensions = 4;
  if (!itksys::SystemTools::FileIsDirectory(input))
  {
    itk::ImageFileIntegrity::CheckReadable(input);
    auto io = itk::ImageIOFactory::CreateImageIO(input.c_str(), itk::ImageIOFactory::FileModeEnum::ReadMode);
    if (!io)
      itkGenericExceptionMacro("cannot read " << input << " as an image");
    io->SetFileName(input);
    io->ReadImageInformation();
    dimensions = io->GetNumberOfDimensions();
    if (dimensions == 4 && io->GetDimensions(3) == 1)
      phase = std::max(phase, 0);
  }
  if (dimensions < 4)
  {
    if (phase > 0)
      itkGenericExceptionMacro("" << input << " is a 3D image: it has no phase " << phase);
    auto reader = itk::ImageFileReader<FrameType>::New();
    reader->SetFileName(input);
    reader->Update();
    FrameType::Pointer frame = reader->GetOutput();
    frame->DisconnectPipeline();
    return frame;
  }
  bool       fromDicom = false;
  const auto sequence = ReadSequence(input, series, fromDicom);
  const auto frames = sequence->GetLargestPossibleRegion().GetSize(3);
  if (phase < 0)
    itkGenericExceptionMacro("" << input << " holds " << frames << " phases: choose one with --phase (0-" << frames - 1
                                << ")");
  if (static_cast<unsigned int>(phase) >= frames)
    itkGenericExceptionMacro("--phase " << phase << " is beyond the " << frames << " phases of " << input);
  return itk::SequenceFrameExtractor<SequenceType>::Extract(sequence, static_cast<unsigned int>(phase));
}

/** Whether the input is a cine study (a folder, or an image file of more than one time frame). */
inline bool
IsStudy(const std::string & input)
{
  if (itksys::SystemTools::FileIsDirectory(input))
    return true;
  auto io = itk::ImageIOFactory::CreateImageIO(input.c_str(), itk::ImageIOFactory::FileModeEnum::ReadMode);
  if (!io)
    itkGenericExceptionMacro("cannot read " << input << " as an image");
  io->SetFileName(input);
  io->ReadImageInformation();
  return io->GetNumberOfDimensions() == 4 && io->GetDimensions(3) > 1;
}

using InitializerType = itk::LeftVentricleInitializer<SequenceType>;

/** The LV found in a cine study by LeftVentricleInitializer (the modality: bright, black or spect), from which
 * the single-frame tools take what the user did not give: the boundary criteria and the model's start pose. */
inline InitializerType::Pointer
MeasureStudy(const std::string & input, const std::string & modality, const std::string & series = "")
{
  bool       fromDicom = false;
  const auto sequence = ReadSequence(input, series, fromDicom);
  auto       initializer = InitializerType::New();
  initializer->SetSequence(sequence);
  initializer->SetModality(modality == "black"   ? InitializerType::ModalityType::BlackBloodMR
                           : modality == "spect" ? InitializerType::ModalityType::SPECT
                                                 : InitializerType::ModalityType::BrightBloodMR);
  initializer->Compute();
  if (!initializer->GetModalityWarning().empty())
    std::cerr << "warning: " << initializer->GetModalityWarning() << "\n";
  std::cerr << "measured from the study: LV centre " << initializer->GetCentre() << " mm, long axis (apex to base) "
            << initializer->GetLongAxis() << ", blood " << initializer->GetBloodIntensity() << ", myocardium "
            << initializer->GetMyocardiumIntensity() << ", ED frame " << initializer->GetEndDiastolicFrame() << "\n";
  return initializer;
}

/** The value of option `name` in argv, or `fallback`. */
inline std::string
OptionValue(int argc, char * argv[], const std::string & name, const std::string & fallback)
{
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name)
      return argv[i + 1];
  return fallback;
}

/** bright, black or spect as the analyzer's modality; exits with a message otherwise. */
inline AnalyzerType::ModalityType
ParseModality(const std::string & name)
{
  if (name == "bright")
    return AnalyzerType::ModalityType::BrightBloodMR;
  if (name == "black")
    return AnalyzerType::ModalityType::BlackBloodMR;
  if (name != "spect")
  {
    std::cerr << "unknown modality '" << name << "' (bright, black, spect)\n";
    ExitOnBadOption();
  }
  return AnalyzerType::ModalityType::SPECT;
}

inline void
CheckWritten(const std::ostream & stream, const std::string & file)
{
  if (!stream)
    itkGenericExceptionMacro("cannot write " << file);
}

/** volumes.csv (frame, time_ms, cavity_ml, myocardium_ml, imaged_cavity_ml), slices.csv (frame, slice,
 * section_mm2: the cavity's section by each slice's plane, what a contour on that slice encloses), strain_aha.csv
 * (frame, segment, Err, Ecc, Ell; segment "global" for the whole myocardium) and models.pvd with one .vtu per
 * frame. */
inline void
WriteAnalysis(const AnalyzerType * analyzer, const std::string & directory)
{
  const unsigned int N = analyzer->GetNumberOfFrames();
  const auto         times = analyzer->GetFrameTimes();
  {
    const std::string file = directory + "/volumes.csv";
    std::ofstream     csv(file.c_str());
    csv << "frame,time_ms,cavity_ml,myocardium_ml,imaged_cavity_ml\n" << std::setprecision(8);
    for (unsigned int t = 0; t < N; ++t)
      csv << t << "," << times[t] << "," << analyzer->GetCavityVolumes()[t] / 1000 << ","
          << analyzer->GetMyocardiumVolumes()[t] / 1000 << "," << analyzer->GetImagedCavityVolumes()[t] / 1000 << "\n";
    CheckWritten(csv, file);
  }
  {
    const std::string file = directory + "/slices.csv";
    std::ofstream     csv(file.c_str());
    csv << "frame,slice,section_mm2\n" << std::setprecision(8);
    for (unsigned int t = 0; t < N; ++t)
    {
      const auto areas = analyzer->SliceSectionAreas(t);
      for (size_t k = 0; k < areas.size(); ++k)
        csv << t << "," << k << "," << areas[k] << "\n";
    }
    CheckWritten(csv, file);
  }
  {
    const std::string file = directory + "/strain_aha.csv";
    std::ofstream     csv(file.c_str());
    csv << "frame,segment,Err,Ecc,Ell\n" << std::setprecision(6);
    for (unsigned int t = 0; t < N; ++t)
    {
      for (const auto & segment : analyzer->GetSegmentStrains(t))
        csv << t << "," << segment.first << "," << segment.second.Radial << "," << segment.second.Circumferential << ","
            << segment.second.Longitudinal << "\n";
      const auto & g = analyzer->GetGlobalStrain(t);
      csv << t << ",global," << g.Radial << "," << g.Circumferential << "," << g.Longitudinal << "\n";
    }
    CheckWritten(csv, file);
  }
  auto series = itk::BiomechanicalModelSeriesWriter::New();
  series->SetFileName(directory + "/models.pvd");
  for (unsigned int t = 0; t < N; ++t)
    series->AddFrame(analyzer->GetModel(t), times[t]);
}
} // namespace dbm_example

#endif
