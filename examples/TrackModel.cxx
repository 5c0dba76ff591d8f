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
// TrackModel: the fifth stage on its own (section 5). A model already fitted to one frame of a 4D study is
// tracked through the cycle (TemporalMeshTracker, set up by CardiacMotionAnalyzer from the image: boundary
// criteria from the measured intensities, base planes per frame) and quantified (section 6).

#include "dbmStudyIO.h"
#include "dbmExampleOptions.h"
#include "itkBiomechanicalModelFileReader.h"

#include "itkMetaImageIOFactory.h"
#include "itkNiftiImageIOFactory.h"

#include <iomanip>
#include <iostream>

namespace
{
void
Usage(const char * name)
{
  std::cout << "Usage: " << name << " MODEL IMAGE4D --output-dir DIR [options]\n"
            << "MODEL is fitted to the start frame of IMAGE4D (a 4D image file or a cine DICOM folder), e.g. by\n"
            << "DeformModel. Writes DIR/models.pvd (+ one .vtu per frame, with strain and stress), DIR/volumes.csv\n"
            << "(frame, time_ms, cavity_ml, myocardium_ml, imaged_cavity_ml), DIR/slices.csv (frame, slice,\n"
            << "section_mm2: the cavity's section by each slice's plane) and DIR/strain_aha.csv (frame, segment,\n"
            << "Err, Ecc, Ell), and prints EDV, ESV and EF.\n"
            << "Options:\n"
            << "  --output-dir DIR   output folder (required)\n"
            << "  --start-frame N    the frame MODEL is fitted to (default: the end-diastolic frame found)\n"
            << "  --modality M       bright (default), black or spect\n"
            << "  --extent E         search distance along the normals, mm (default 10)\n"
            << "  --series UID       the SeriesInstanceUID when the folder holds several stacks\n";
}
} // namespace

int
main(int argc, char * argv[])
{
  std::string positional[2], outputDirectory, series;
  int         count = 0, startFrame = -1;
  double      extent = 10.0;
  auto        modality = dbm_example::AnalyzerType::ModalityType::BrightBloodMR;
  for (int i = 1; i < argc; ++i)
  {
    const std::string option = argv[i];
    const auto        value = [&]() {
      dbm_example::RequireValues(argc, argv, i, 1);
      return argv[++i];
    };
    if (option == "--help" || option == "-h")
    {
      Usage(argv[0]);
      return 0;
    }
    else if (option == "--output-dir")
      outputDirectory = value();
    else if (option == "--start-frame")
      startFrame = static_cast<int>(dbm_example::ParseCount(option, value(), 0, 10000));
    else if (option == "--extent")
      extent = dbm_example::ParseNumber(option, value(), 0.5, 100.0);
    else if (option == "--series")
      series = value();
    else if (option == "--modality")
      modality = dbm_example::ParseModality(value());
    else if (!option.empty() && option[0] == '-')
    {
      std::cerr << "unknown option " << option << " (see --help)\n";
      return 1;
    }
    else if (count < 2)
      positional[count++] = option;
    else
    {
      std::cerr << "unexpected argument " << option << " (see --help)\n";
      return 1;
    }
  }
  if (count != 2 || outputDirectory.empty())
  {
    std::cerr << "give MODEL, IMAGE4D and --output-dir DIR (see --help)\n";
    return 1;
  }
  itk::NiftiImageIOFactory::RegisterOneFactory();
  itk::MetaImageIOFactory::RegisterOneFactory();
  try
  {
    auto reader = itk::BiomechanicalModelFileReader::New();
    reader->SetFileName(positional[0]);
    reader->Update();
    bool       fromDicom = false;
    const auto sequence = dbm_example::ReadSequence(positional[1], series, fromDicom);
    itksys::SystemTools::MakeDirectory(outputDirectory);
    if (!itksys::SystemTools::FileIsDirectory(outputDirectory))
      itkGenericExceptionMacro("cannot create the output folder " << outputDirectory);

    auto analyzer = dbm_example::AnalyzerType::New();
    analyzer->SetSequence(sequence);
    analyzer->SetModality(modality);
    analyzer->SetSearchExtent(extent);
    analyzer->SetStartModel(reader->GetOutput());
    analyzer->SetStartFrame(startFrame);
    analyzer->Initialize();
    auto * tracker = analyzer->GetModifiableTracker();
    // The two passes run at once (TemporalMeshTracker::ConcurrentPasses), so their frames interleave.
    tracker->AddObserver(itk::IterationEvent(), [tracker](const itk::EventObject &) {
      using Pass = dbm_example::AnalyzerType::TrackerType::PassType;
      const Pass pass = tracker->GetCurrentPass();
      std::cerr << "track: "
                << (pass == Pass::StartFrameFit ? "start frame"
                    : pass == Pass::Forward     ? "forward"
                                                : "backward")
                << ", frame " << tracker->GetCurrentFrame() << "\n";
    });
    analyzer->Track();
    analyzer->Quantify();
    dbm_example::WriteAnalysis(analyzer, outputDirectory);
    const auto & s = analyzer->GetSummary().Closed;
    std::cout << std::setprecision(4) << "EDV " << s.EndDiastolicVolume / 1000 << " mL (frame " << s.EndDiastolicFrame
              << "), ESV " << s.EndSystolicVolume / 1000 << " mL (frame " << s.EndSystolicFrame << "), EF "
              << 100 * s.EjectionFraction << " %\n";
    for (const auto & w : analyzer->GetWarnings())
      std::cerr << "warning: " << w << "\n";
    std::cout << "written: " << outputDirectory << "/{models.pvd,volumes.csv,slices.csv,strain_aha.csv}\n";
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << "error: " << e.GetDescription() << std::endl;
    return 1;
  }
  catch (const std::exception & e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
