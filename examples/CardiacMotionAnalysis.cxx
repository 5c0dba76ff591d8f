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
// CardiacMotionAnalysis: a cine study in; the tracked LV model, volumes, EF, strain and figures out
// (Sermesant et al. 2003, sections 3-6, through itk::CardiacMotionAnalyzer). The program only reads, calls the
// analyzer and writes; every number it writes is computed in the library.

#include "dbmStudyIO.h"
#include "dbmExampleOptions.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkModelSliceOverlay.h"
#include "itkSequenceFrameExtractor.h"

#include "itkImageFileIntegrity.h"
#include "itkImageFileWriter.h"
#include "itkMetaImageIOFactory.h"
#include "itkNiftiImageIOFactory.h"
#include "itkPNGImageIOFactory.h"
#include "itksys/SystemTools.hxx"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#ifndef DBM_PLOT_SCRIPT
#  define DBM_PLOT_SCRIPT ""
#endif

namespace
{
using dbm_example::AnalyzerType;
using dbm_example::SequenceType;
using ModalityType = AnalyzerType::ModalityType;
using PhantomType = itk::CardiacPhantomImageSource<SequenceType>;

void
Usage(const char * name)
{
  std::cout
    << "Usage: " << name << " INPUT --output-dir DIR [options]\n"
    << "       " << name << " --phantom bffe|blackblood|spect --output-dir DIR [options]\n"
    << "INPUT is a cine MRI DICOM folder (short-axis stack, all phases) or a 4D image (x, y, slice, time: .nii,\n"
    << ".nii.gz, .mha). With no other option the program finds the LV, builds the generic model to its size,\n"
    << "fits the end-diastolic frame (affine ICP, then the tensor-mass model), tracks the cycle and quantifies.\n"
    << "Writes into DIR: summary.json, volumes.csv, slices.csv (the cavity's section on every slice and\n"
    << "frame), strain_aha.csv, models.pvd (+ one .vtu per frame),\n"
    << "overlays/ (contours on every slice at ED and ES), volume_curve.png and strain_bullseye.png (when\n"
    << "/usr/bin/python3 has matplotlib), and study.nii.gz when the input was DICOM.\n"
    << "Options:\n"
    << "  --output-dir DIR   output folder (required)\n"
    << "  --modality M       bright (bright-blood cine MR, default), black (black-blood MR) or spect\n"
    << "  --series UID       the SeriesInstanceUID to read when the folder holds several stacks\n"
    << "  --extent E         search distance of the local fit along the normals, mm (default 10; ICP twice)\n"
    << "  --weight W         external-force weight of the local fit, relative to the stiffness (default 0.2\n"
    << "                     at 1.5 mm in-plane or finer, 0.2 x 1.5 / spacing on coarser grids)\n"
    << "  --iterations N     step cap of each local fit (default 1000)\n"
    << "  --epicardial-neighbourhood-tolerance T  drop an epicardial match farther than T image spacings along\n"
    << "                     the normal from its neighbours' matches (default 0: off; 4 holds lone spikes;\n"
    << "                     CardiacMotionAnalyzer::EpicardialNeighbourhoodTolerance)\n"
    << "  --minimum-wall W   the least myocardium (mm) a match leaves before the wall's other side, so that the\n"
    << "                     endocardium does not take the outer edge of epicardial fat (default: one\n"
    << "                     in-plane pixel; BoundaryPointSearch::MinimumWallThickness)\n"
    << "  --subdivision S    split of the generic model's cells: kuhn (default) or reflected (mirror-symmetric,\n"
    << "                     so that the model does not twist as it contracts; LeftVentricleModelSource::Subdivision)\n"
    << "  --rest-shape-updates N  rest-shape updates of each local fit (default 2, see\n"
    << "                     TensorMassDeformableMeshFilter::NumberOfRestShapeUpdates)\n"
    << "  --no-hold-apex     let the cavity's apex pass the apical edge of the most apical slice with cavity\n"
    << "                     (CardiacMotionAnalyzer::HoldApex; held by default in MR, never in SPECT)\n"
    << "  --no-slice-normalization  fit the slices as they are, without evening out their intensity levels\n"
    << "                     (CardiacMotionAnalyzer::NormalizeSliceIntensities; on by default)\n"
    << "  --slab-partial-volume  place the apical cap within its thick slice by the slice's partial volume\n"
    << "                     (CardiacMotionAnalyzer::SlabPartialVolume; off by default: it helped the\n"
    << "                     black-blood phantom and not the real bright-blood hearts, see the README)\n"
    << "  --match-reuse-distance D  keep a vertex's match while its profile moves by at most D mm instead of\n"
    << "                     searching again at every step: a third less tracking time at 0.05\n"
    << "                     (CardiacMotionAnalyzer::MatchReuseDistance; default 0, see the README)\n"
    << "  --mean-of-strain   segment and global strains as the mean of the tetrahedra's strain, instead of the\n"
    << "                     strain of their mean deformation (CardiacMotionAnalyzer::AverageDeformationGradient,\n"
    << "                     on by default: the mean of the strain reads a rippled wall as stretched)\n"
    << "  --no-figures       skip the PNG overlays and plots\n"
    << "Phantom options (with --phantom): --ef F (default 0.55), --frames N, --noise none|gaussian|rician\n"
    << "  (default: rician for the MR presets, which are magnitude images; gaussian for spect, counts),\n"
    << "  --snr S (default 20), --seed N\n";
}

std::string
ModalityName(ModalityType m)
{
  return m == ModalityType::BrightBloodMR ? "bright" : m == ModalityType::BlackBloodMR ? "black" : "spect";
}

// Runs the plotting script (matplotlib) when the system Python has it; figures are optional, numbers are not.
void
Plot(const std::string & directory)
{
  std::string script = DBM_PLOT_SCRIPT;
  if (script.empty() || !itksys::SystemTools::FileExists(script))
  {
    std::cerr << "figures: plot script not found, volume curve and bull's-eye skipped\n";
    return;
  }
  const std::string python = "/usr/bin/python3";
  if (!itksys::SystemTools::FileExists(python))
  {
    std::cerr << "figures: " << python << " not found, volume curve and bull's-eye skipped\n";
    return;
  }
  const std::string command = python + " '" + script + "' '" + directory + "'";
  if (std::system(command.c_str()) != 0)
  {
    std::cerr << "figures: the plot script failed (is python3-matplotlib installed?)\n";
  }
}
} // namespace

int
main(int argc, char * argv[])
{
  std::string input, outputDirectory, series, phantomPreset, noise;
  std::string modality;
  double      extent = 10.0, weight = -1.0, ef = 0.55, snr = 20.0, minimumWall = -1.0, neighbourhood = 0.0, reuse = 0.0;
  unsigned    iterations = 1000, frames = 0, seed = 2003;
  bool        figures = true, holdApex = true, normalizeSlices = true, slabPartialVolume = false, meanStrain = false;
  auto        subdivision = itk::LeftVentricleModelSource::SubdivisionType::Kuhn;
  int         restUpdates = -1;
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
    else if (option == "--phantom")
      phantomPreset = value();
    else if (option == "--modality")
      modality = value();
    else if (option == "--series")
      series = value();
    else if (option == "--extent")
      extent = dbm_example::ParseNumber(option, value(), 0.5, 100.0);
    else if (option == "--weight")
      weight = dbm_example::ParseNumber(option, value(), 1e-4, 100.0);
    else if (option == "--rest-shape-updates")
      restUpdates = static_cast<int>(dbm_example::ParseCount(option, value(), 0, 20));
    else if (option == "--subdivision")
      subdivision = dbm_example::ParseSubdivision(option, value());
    else if (option == "--epicardial-neighbourhood-tolerance")
      neighbourhood = dbm_example::ParseNumber(option, value(), 0.0, 1000.0);
    else if (option == "--minimum-wall")
      minimumWall = dbm_example::ParseNumber(option, value(), 0.0, 100.0);
    else if (option == "--iterations")
      iterations = dbm_example::ParseCount(option, value(), 1, 1000000);
    else if (option == "--ef")
      ef = dbm_example::ParseNumber(option, value(), 0.05, 0.9);
    else if (option == "--frames")
      frames = dbm_example::ParseCount(option, value(), 4, 200);
    else if (option == "--noise")
      noise = value();
    else if (option == "--snr")
      snr = dbm_example::ParseNumber(option, value(), 1.0, 1e6);
    else if (option == "--seed")
      seed = dbm_example::ParseCount(option, value(), 0, 4000000000u);
    else if (option == "--no-figures")
      figures = false;
    else if (option == "--no-hold-apex")
      holdApex = false;
    else if (option == "--no-slice-normalization")
      normalizeSlices = false;
    else if (option == "--slab-partial-volume")
      slabPartialVolume = true;
    else if (option == "--match-reuse-distance")
      reuse = dbm_example::ParseNumber(option, value(), 0.0, 10.0);
    else if (option == "--mean-of-strain")
      meanStrain = true;
    else if (!option.empty() && option[0] == '-')
    {
      std::cerr << "unknown option " << option << " (see --help)\n";
      return 1;
    }
    else if (input.empty())
      input = option;
    else
    {
      std::cerr << "one input only (got '" << input << "' and '" << option << "')\n";
      return 1;
    }
  }
  if (outputDirectory.empty() || (input.empty() == phantomPreset.empty()))
  {
    std::cerr << "give one INPUT (or --phantom PRESET) and --output-dir DIR (see --help)\n";
    return 1;
  }
  const bool   modalityGiven = !modality.empty();
  ModalityType modalityType = modalityGiven ? dbm_example::ParseModality(modality) : ModalityType::BrightBloodMR;
  itk::NiftiImageIOFactory::RegisterOneFactory();
  itk::MetaImageIOFactory::RegisterOneFactory();
  itk::PNGImageIOFactory::RegisterOneFactory();
  try
  {
    itksys::SystemTools::MakeDirectory(outputDirectory);
    if (!itksys::SystemTools::FileIsDirectory(outputDirectory))
    {
      itkGenericExceptionMacro("cannot create the output folder " << outputDirectory);
    }

    // Input: the phantom, a DICOM folder or a 4D image file.
    SequenceType::Pointer                        sequence;
    bool                                         fromDicom = false;
    itk::VentricularFunction::VolumeCurveSummary exact;
    std::string                                  inputDescription = input;
    if (!phantomPreset.empty())
    {
      auto phantom = PhantomType::New();
      if (phantomPreset == "bffe")
        phantom->SetGridPreset(PhantomType::GridPresetType::BFFE256x256x18);
      else if (phantomPreset == "blackblood")
        phantom->SetGridPreset(PhantomType::GridPresetType::BlackBlood256x256x9);
      else if (phantomPreset == "spect")
        phantom->SetGridPreset(PhantomType::GridPresetType::SPECT64);
      else
        itkGenericExceptionMacro("unknown phantom preset '" << phantomPreset << "' (bffe, blackblood, spect)");
      if (frames > 0)
        phantom->SetNumberOfFrames(frames);
      phantom->GetModifiablePhantom()->SetEjectionFraction(ef);
      if (noise.empty())
        noise = phantomPreset == "spect" ? "gaussian" : "rician";
      if (noise == "none")
        phantom->SetNoise(PhantomType::NoiseType::None);
      else if (noise == "gaussian")
        phantom->SetNoise(PhantomType::NoiseType::Gaussian);
      else if (noise == "rician")
        phantom->SetNoise(PhantomType::NoiseType::Rician);
      else
        itkGenericExceptionMacro("unknown noise '" << noise << "' (none, gaussian, rician)");
      phantom->SetSignalToNoiseRatio(snr);
      phantom->SetSeed(seed);
      if (!modalityGiven)
      {
        modalityType = phantom->GetModality() == PhantomType::ModalityType::BlackBloodMR ? ModalityType::BlackBloodMR
                       : phantom->GetModality() == PhantomType::ModalityType::SPECT      ? ModalityType::SPECT
                                                                                         : ModalityType::BrightBloodMR;
      }
      std::cerr << "input: phantom " << phantomPreset << ", exact EDV "
                << phantom->GetModifiablePhantom()->GetCavityVolume(0.0) / 1000 << " mL, EF "
                << 100 * phantom->GetModifiablePhantom()->GetTrueEjectionFraction() << " %\n";
      phantom->Update();
      sequence = phantom->GetOutput();
      sequence->DisconnectPipeline();
      inputDescription = "phantom:" + phantomPreset;
      // The phantom's exact answer at its frames, for the summary (what the program's result is judged by).
      std::vector<double> volumes;
      for (unsigned int t = 0; t < phantom->GetNumberOfFrames(); ++t)
        volumes.push_back(phantom->GetModifiablePhantom()->GetCavityVolume(phantom->GetFramePhase(t)));
      exact = itk::VentricularFunction::SummarizeVolumeCurve(volumes);
    }
    else
    {
      std::cerr << "input: reading " << input << "\n";
      sequence = dbm_example::ReadSequence(input, series, fromDicom);
    }
    const auto size = sequence->GetLargestPossibleRegion().GetSize();
    std::cerr << "input: " << size[0] << " x " << size[1] << " x " << size[2] << " voxels, " << size[3] << " frames, "
              << sequence->GetSpacing()[0] << " x " << sequence->GetSpacing()[1] << " x " << sequence->GetSpacing()[2]
              << " mm, " << sequence->GetSpacing()[3] << " ms per frame\n";
    if (fromDicom)
    {
      auto writer = itk::ImageFileWriter<SequenceType>::New();
      writer->SetInput(sequence);
      writer->SetFileName(outputDirectory + "/study.nii.gz");
      writer->UseCompressionOn();
      itk::ImageFileIntegrity::Write(writer.GetPointer());
    }

    auto analyzer = AnalyzerType::New();
    analyzer->SetSequence(sequence);
    analyzer->SetModality(modalityType);
    analyzer->SetSearchExtent(extent);
    analyzer->SetEpicardialNeighbourhoodTolerance(neighbourhood);
    analyzer->SetHoldApex(holdApex);
    analyzer->SetSlabPartialVolume(slabPartialVolume);
    analyzer->SetMatchReuseDistance(reuse);
    analyzer->GetModifiableModelSource()->SetSubdivision(subdivision);
    analyzer->SetNormalizeSliceIntensities(normalizeSlices);
    analyzer->SetAverageDeformationGradient(!meanStrain);
    std::cerr << "initialise: finding the LV (" << ModalityName(modalityType) << ")\n";
    analyzer->Initialize();
    for (const auto & w : analyzer->GetWarnings())
      std::cerr << "warning: " << w << "\n";
    const auto * init = analyzer->GetModifiableInitializer();
    std::cerr << "initialise: ED frame " << init->GetEndDiastolicFrame() << ", ES frame " << init->GetEndSystolicFrame()
              << ", LV on slices " << init->GetApicalSlice() << "-" << init->GetBasalSlice() << ", cavity "
              << init->GetEndDiastolicVolume() / 1000 << " mL\n";
    auto * tracker = analyzer->GetModifiableTracker();
    auto * deform = tracker->GetModifiableDeformableFilter();
    if (weight > 0.0)
      deform->SetExternalWeight(weight);
    deform->SetMaximumNumberOfIterations(iterations);
    if (restUpdates >= 0)
      deform->SetNumberOfRestShapeUpdates(static_cast<unsigned int>(restUpdates));
    if (minimumWall >= 0.0)
    {
      deform->GetModifiableBoundarySearch()->SetMinimumWallThickness(minimumWall);
      tracker->GetModifiableRegistration()->GetModifiableBoundarySearch()->SetMinimumWallThickness(minimumWall);
    }
    tracker->AddObserver(itk::IterationEvent(), [tracker, &size](const itk::EventObject &) {
      const auto pass = tracker->GetCurrentPass();
      std::cerr << "track: "
                << (pass == AnalyzerType::TrackerType::PassType::StartFrameFit ? "start frame fit"
                    : pass == AnalyzerType::TrackerType::PassType::Forward     ? "forward, frame "
                                                                               : "backward, frame ")
                << (pass == AnalyzerType::TrackerType::PassType::StartFrameFit
                      ? std::string()
                      : std::to_string(tracker->GetCurrentFrame()))
                << " (" << size[3] << " frames)\n";
    });
    analyzer->Track();
    std::cerr << "quantify: volumes and strain per frame\n";
    analyzer->Quantify();

    // Numbers.
    const auto & s = analyzer->GetSummary();
    const auto   N = analyzer->GetNumberOfFrames();
    dbm_example::WriteAnalysis(analyzer, outputDirectory);
    {
      const std::string file = outputDirectory + "/summary.json";
      std::ofstream     json(file.c_str());
      // A JSON list of the values of a point, a vector or a std::vector.
      const auto list = [](const auto & values) {
        std::ostringstream text;
        text << std::setprecision(6) << "[";
        const char * separator = "";
        for (const double value : values)
        {
          text << separator << value;
          separator = ", ";
        }
        text << "]";
        return text.str();
      };
      // Disc summation over every slice, as contoured volumes are measured (the fitted cavity's sections).
      std::vector<unsigned int> slices(size[2]);
      for (unsigned int k = 0; k < size[2]; ++k)
        slices[k] = k;
      std::vector<double> discVolumes(N);
      for (unsigned int t = 0; t < N; ++t)
        discVolumes[t] = analyzer->DiscSummationVolume(t, slices);
      const auto  disc = itk::VentricularFunction::SummarizeVolumeCurve(discVolumes);
      std::string quotedInput;
      for (const char c : inputDescription)
      {
        if (c == '"' || c == '\\')
          quotedInput += '\\';
        quotedInput += c;
      }
      json << std::setprecision(6) << "{\n"
           << "  \"input\": \"" << quotedInput << "\",\n"
           << "  \"frames\": " << N << ",\n"
           << "  \"EDV_ml\": " << s.Closed.EndDiastolicVolume / 1000 << ",\n"
           << "  \"ESV_ml\": " << s.Closed.EndSystolicVolume / 1000 << ",\n"
           << "  \"SV_ml\": " << s.Closed.StrokeVolume / 1000 << ",\n"
           << "  \"EF_percent\": " << 100 * s.Closed.EjectionFraction << ",\n"
           << "  \"ED_frame\": " << s.Closed.EndDiastolicFrame << ",\n"
           << "  \"ES_frame\": " << s.Closed.EndSystolicFrame << ",\n"
           << "  \"LV_mass_g\": " << s.Mass << ",\n"
           << "  \"GLS_percent\": " << s.GLS << ",\n"
           << "  \"GCS_percent\": " << s.GCS << ",\n"
           << "  \"GRS_percent\": " << s.GRS << ",\n"
           << "  \"imaged_slab\": {\"EDV_ml\": " << s.Imaged.EndDiastolicVolume / 1000
           << ", \"ESV_ml\": " << s.Imaged.EndSystolicVolume / 1000
           << ", \"EF_percent\": " << 100 * s.Imaged.EjectionFraction << "},\n"
           << "  \"disc_summation\": {\"EDV_ml\": " << disc.EndDiastolicVolume / 1000
           << ", \"ESV_ml\": " << disc.EndSystolicVolume / 1000 << ", \"EF_percent\": " << 100 * disc.EjectionFraction
           << ", \"ED_frame\": " << disc.EndDiastolicFrame << ", \"ES_frame\": " << disc.EndSystolicFrame << "},\n"
           << "  \"cycle_closure_error_mm\": " << tracker->GetCycleClosureError() << ",\n";
      if (!phantomPreset.empty())
        json << "  \"phantom_exact\": {\"EDV_ml\": " << exact.EndDiastolicVolume / 1000
             << ", \"ESV_ml\": " << exact.EndSystolicVolume / 1000
             << ", \"EF_percent\": " << 100 * exact.EjectionFraction << "},\n";
      json << "  \"parameters\": {\n"
           << "    \"modality\": {\"value\": \"" << ModalityName(modalityType) << "\", \"automatic\": "
           << (modalityGiven           ? "false"
               : phantomPreset.empty() ? "false"
                                       : "true")
           << "},\n"
           << "    \"search_extent_mm\": {\"value\": " << extent << ", \"automatic\": false},\n"
           << "    \"epicardial_neighbourhood_tolerance\": {\"value\": " << neighbourhood
           << ", \"automatic\": false},\n"
           << "    \"minimum_wall_mm\": {\"value\": "
           << deform->GetModifiableBoundarySearch()->GetMinimumWallThickness()
           << ", \"automatic\": " << (minimumWall >= 0.0 ? "false" : "true") << "},\n"
           << "    \"external_weight\": {\"value\": " << deform->GetExternalWeight()
           << ", \"automatic\": " << (weight > 0.0 ? "false" : "true") << "},\n"
           << "    \"iterations\": {\"value\": " << iterations << ", \"automatic\": false},\n"
           << "    \"subdivision\": {\"value\": \""
           << dbm_example::SubdivisionName(analyzer->GetModifiableModelSource()->GetSubdivision())
           << "\", \"automatic\": false},\n"
           << "    \"hold_apex\": {\"value\": " << (deform->GetHasApexPlane() ? "true" : "false")
           << ", \"automatic\": false},\n"
           << "    \"slice_normalization\": {\"value\": " << (normalizeSlices ? "true" : "false")
           << ", \"automatic\": false},\n"
           << "    \"slab_partial_volume\": {\"value\": " << (slabPartialVolume ? "true" : "false")
           << ", \"automatic\": false},\n"
           << "    \"match_reuse_distance_mm\": {\"value\": " << reuse << ", \"automatic\": false},\n"
           << "    \"segment_strain\": {\"value\": \"" << (meanStrain ? "mean_of_strain" : "strain_of_mean_deformation")
           << "\", \"automatic\": false},\n"
           << "    \"slice_intensity_scales\": {\"value\": " << list(analyzer->GetSliceIntensityScales())
           << ", \"automatic\": true},\n"
           << "    \"start_frame\": {\"value\": " << init->GetEndDiastolicFrame() << ", \"automatic\": true},\n"
           << "    \"lv_centre_mm\": {\"value\": " << list(init->GetCentre()) << ", \"automatic\": true},\n"
           << "    \"long_axis\": {\"value\": " << list(init->GetLongAxis()) << ", \"automatic\": true},\n"
           << "    \"endocardial_radius_mm\": {\"value\": " << init->GetEndocardialRadius()
           << ", \"automatic\": true},\n"
           << "    \"cavity_length_mm\": {\"value\": " << init->GetCavityLength() << ", \"automatic\": true},\n"
           << "    \"wall_thickness_mm\": {\"value\": " << init->GetWallThickness() << ", \"automatic\": true},\n"
           << "    \"apical_slice\": {\"value\": " << init->GetApicalSlice() << ", \"automatic\": true},\n"
           << "    \"basal_slice\": {\"value\": " << init->GetBasalSlice() << ", \"automatic\": true},\n"
           << "    \"blood_intensity\": {\"value\": " << init->GetBloodIntensity() << ", \"automatic\": true},\n"
           << "    \"myocardium_intensity\": {\"value\": " << init->GetMyocardiumIntensity()
           << ", \"automatic\": true}\n"
           << "  },\n"
           << "  \"warnings\": [";
      const auto & warnings = analyzer->GetWarnings();
      for (size_t k = 0; k < warnings.size(); ++k)
        json << (k ? ", " : "") << "\"" << warnings[k] << "\"";
      json << "]\n}\n";
      dbm_example::CheckWritten(json, file);
    }

    // Figures: contours on every slice at ED and ES, then the plots.
    if (figures)
    {
      const std::string overlays = outputDirectory + "/overlays";
      itksys::SystemTools::MakeDirectory(overlays);
      for (const unsigned int t : { s.Closed.EndDiastolicFrame, s.Closed.EndSystolicFrame })
      {
        const auto frame = itk::SequenceFrameExtractor<SequenceType>::Extract(sequence, t);
        for (unsigned int k = 0; k < size[2]; ++k)
        {
          auto               writer = itk::ImageFileWriter<itk::ModelSliceOverlay::OverlayImageType>::New();
          std::ostringstream name;
          name << overlays << "/" << (t == s.Closed.EndDiastolicFrame ? "ED" : "ES") << "_frame" << std::setw(2)
               << std::setfill('0') << t << "_slice" << std::setw(2) << k << ".png";
          writer->SetInput(itk::ModelSliceOverlay::Render(frame, k, analyzer->GetModel(t), size[0] < 128 ? 4 : 2));
          writer->SetFileName(name.str());
          itk::ImageFileIntegrity::Write(writer.GetPointer());
        }
      }
      Plot(outputDirectory);
    }

    std::cout << std::setprecision(4) << "EDV " << s.Closed.EndDiastolicVolume / 1000 << " mL (frame "
              << s.Closed.EndDiastolicFrame << "), ESV " << s.Closed.EndSystolicVolume / 1000 << " mL (frame "
              << s.Closed.EndSystolicFrame << "), EF " << 100 * s.Closed.EjectionFraction << " %, LV mass " << s.Mass
              << " g, GLS " << s.GLS << " %, GCS " << s.GCS << " %, GRS " << s.GRS << " %\n";
    for (const auto & w : analyzer->GetWarnings())
      std::cerr << "warning: " << w << "\n";
    std::cout << "written: " << outputDirectory << "/{summary.json,volumes.csv,slices.csv,strain_aha.csv,models.pvd}\n";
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
